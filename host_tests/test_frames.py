"""test_frames.py - demsim run vtk=DIR dump=FILE read back by real readers (make test:
DEMSIM set): VTK's vtkXMLPolyDataReader when python3-vtk9 is installed (point and line
counts, arrays, values equal to the discs CSV and the time series), and a parser of
LAMMPS text dumps (the format OVITO reads)."""
import os
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

try:
    import vtk
except ImportError:
    vtk = None


def csv_rows(path):
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if l.strip()]
    head = lines[0].split(",")
    return [dict(zip(head, l.split(","))) for l in lines[1:]]


def parse_dump(path):
    """Blocks of a LAMMPS text dump: (timestep, box bounds, columns, rows)."""
    blocks = []
    with open(path) as f:
        lines = f.read().split("\n")
    k = 0
    while k < len(lines) and lines[k]:
        assert lines[k] == "ITEM: TIMESTEP", lines[k]
        step = int(lines[k + 1])
        assert lines[k + 2] == "ITEM: NUMBER OF ATOMS"
        n = int(lines[k + 3])
        assert lines[k + 4].startswith("ITEM: BOX BOUNDS ")
        bounds = [tuple(map(float, lines[k + 5 + d].split())) for d in range(3)]
        assert lines[k + 8].startswith("ITEM: ATOMS ")
        cols = lines[k + 8].split()[2:]
        rows = [dict(zip(cols, map(float, lines[k + 9 + i].split()))) for i in range(n)]
        blocks.append((step, bounds, cols, rows))
        k += 9 + n
    return blocks


class Frames(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.demsim = os.environ.get("DEMSIM")
        if not cls.demsim:
            raise unittest.SkipTest("DEMSIM not set (make test sets it)")
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.tmp.name
        subprocess.run([cls.demsim, "run", "exp=paper-u5", "shear_time=0.3", "output_every=500", "vtk=" + d + "/v",
                        "dump=" + d + "/d.dump", "series=" + d + "/s.csv", "discs=" + d + "/d.csv"], check=True,
                       capture_output=True)
        cls.series = csv_rows(d + "/s.csv")
        cls.discs = csv_rows(d + "/d.csv")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_pvd_lists_two_existing_parts_per_row(self):
        d = self.tmp.name + "/v"
        sets = ET.parse(d + "/run.pvd").getroot().find("Collection").findall("DataSet")
        self.assertEqual(len(sets), 2 * len(self.series))
        for s in sets:
            self.assertTrue(os.path.exists(os.path.join(d, s.get("file"))), s.get("file"))
        times = sorted({float(s.get("timestep")) for s in sets})
        self.assertEqual(times, [float(r["t"]) for r in self.series])

    def test_dump_blocks_equal_the_discs_csv(self):
        blocks = parse_dump(self.tmp.name + "/d.dump")
        self.assertEqual([b[0] for b in blocks], [int(r["step"]) for r in self.series])
        step, bounds, cols, rows = blocks[-1]
        self.assertEqual(cols[:10], ["id", "type", "x", "y", "z", "radius", "mass", "vx", "vy", "vz"])
        mine = [r for r in self.discs if int(r["step"]) == step]
        self.assertEqual(len(rows), len(mine))
        for a, b in zip(rows, mine):
            self.assertEqual(int(a["id"]), int(b["id"]) + 1)
            for k in ("x", "y", "vx", "vy", "omega"):
                self.assertEqual(a[k if k != "omega" else "omegaz"], float(b[k]), k)
        last = self.series[-1]
        self.assertEqual(bounds[1], (float(last["wall_bottom_y"]), float(last["wall_top_y"])))

    @unittest.skipIf(vtk is None, "python3-vtk9 not installed (make deps)")
    def test_vtk_reads_discs_and_contacts(self):
        d = self.tmp.name + "/v"
        last = self.series[-1]
        step = int(last["step"])
        r = vtk.vtkXMLPolyDataReader()
        r.SetFileName("%s/discs_%010d.vtp" % (d, step))
        r.Update()
        pd = r.GetOutput()
        mine = [x for x in self.discs if int(x["step"]) == step]
        self.assertEqual(pd.GetNumberOfPoints(), len(mine))
        self.assertEqual(pd.GetNumberOfVerts(), len(mine))
        arrays = {pd.GetPointData().GetArrayName(k): pd.GetPointData().GetArray(k).GetNumberOfComponents()
                  for k in range(pd.GetPointData().GetNumberOfArrays())}
        self.assertEqual(arrays, {"id": 1, "radius": 1, "mass": 1, "velocity": 3, "omega": 1, "theta": 1,
                                  "stress": 9, "compression": 3})
        for i, row in enumerate(mine):
            self.assertEqual(pd.GetPoint(i)[:2], (float(row["x"]), float(row["y"])))
            self.assertEqual(pd.GetPointData().GetArray("velocity").GetTuple3(i)[:2], (float(row["vx"]), float(row["vy"])))
            self.assertEqual(pd.GetPointData().GetArray("radius").GetValue(i), float(row["r"]))
        c = vtk.vtkXMLPolyDataReader()
        c.SetFileName("%s/contacts_%010d.vtp" % (d, step))
        c.Update()
        cd = c.GetOutput()
        n_contacts = int(last["n_contacts"]) + int(last["n_wall_contacts"])
        self.assertEqual(cd.GetNumberOfLines(), n_contacts + 4)  # and the four walls
        kind = cd.GetCellData().GetArray("kind")
        counts = [sum(1 for k in range(cd.GetNumberOfCells()) if kind.GetValue(k) == v) for v in (0, 1, 2)]
        self.assertEqual(counts, [int(last["n_contacts"]), int(last["n_wall_contacts"]), 4])
        fn = cd.GetCellData().GetArray("fn")
        self.assertTrue(all(fn.GetValue(k) > 0 for k in range(n_contacts)))


if __name__ == "__main__":
    unittest.main()
