"""test_python.py - the Python package (python/demkernel) over the C ABI, with the
system's Python and unittest (make test: DEMKERNEL_LIB, DEM_ABI_LAYOUT and DEMSIM set):
the ctypes mirror against the C compiler's layout, the paper's golden hashes reproduced
from Python, a named experiment equal to demsim's run, errors with the kernel's field,
snapshots, and the arrays."""
import ctypes
import os
import subprocess
import sys
import tempfile
import unittest

import demkernel as dk
from demkernel import _abi

HERE = os.path.dirname(os.path.abspath(__file__))


def golden(name):
    out = []
    with open(os.path.join(HERE, "golden", name)) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                step, h = line.split()[:2]
                out.append((int(step), int(h, 16)))
    return out


class Layout(unittest.TestCase):
    def test_every_struct_matches_the_c_compiler(self):
        exe = os.environ.get("DEM_ABI_LAYOUT")
        if not exe:
            self.skipTest("DEM_ABI_LAYOUT not set (make test sets it)")
        lines = subprocess.run([exe], check=True, capture_output=True, text=True).stdout.split("\n")
        checked = 0
        for line in filter(None, lines):
            name, value = line.rsplit(" ", 1)
            value = int(value)
            if "." in name:
                struct, field = name.split(".")
                field = "default" if field == "def" else field
                self.assertEqual(getattr(_abi.STRUCTS[struct], field).offset, value, name)
            else:
                self.assertEqual(ctypes.sizeof(_abi.STRUCTS[name]), value, name)
            checked += 1
        self.assertGreater(checked, 100)


class Golden(unittest.TestCase):
    def check_hashes(self, w, want, joined=False):
        at = 0
        for step, h in want:
            if step > at:
                w.step(step - at, joined=joined)
                at = step
            self.assertEqual(w.state_hash(), h, "step %d" % step)

    def test_paper_u5_hashes_from_python(self):
        # The C example's case: the kernel's defaults, the default RSA and protocol.
        want = golden("paper_u5.txt")
        w = dk.World()
        self.assertEqual(w.fill_rsa(), 58)
        w.protocol_start(U=5.0)
        self.check_hashes(w, want)
        self.assertEqual(len(want), 21)

    def test_paper_u5_hashes_joined(self):
        # dem_step_joined through compaction, rest and shear: the same golden hashes.
        w = dk.World()
        w.fill_rsa()
        w.protocol_start(U=5.0)
        self.check_hashes(w, golden("paper_u5.txt"), joined=True)

    def test_fixed_point_golden_from_python(self):
        w = dk.World(number="fixed")
        w.fill_rsa()
        w.protocol_start(U=0.05)
        self.check_hashes(w, golden("paper_fixed_u005.txt")[:6])


class Experiment(unittest.TestCase):
    def test_named_experiment_equals_demsim(self):
        demsim = os.environ.get("DEMSIM")
        if not demsim:
            self.skipTest("DEMSIM not set (make test sets it)")
        w = dk.experiment("paper-u0.05", shear_time=0.5)
        w.run_to_end()
        with tempfile.TemporaryDirectory() as d:
            series = os.path.join(d, "s.csv")
            subprocess.run([demsim, "run", "exp=paper-u0.05", "shear_time=0.5", "series=" + series], check=True,
                           capture_output=True)
            with open(series) as f:
                rows = f.read().split("\n")
        header = rows[0].split(",")
        last = [r for r in rows if r][-1].split(",")
        self.assertEqual(int(last[header.index("step")]), w.step_count)
        self.assertEqual(int(last[header.index("state_hash")], 16), w.state_hash())
        self.assertEqual(w.phase, "shear")

    def test_unknown_and_unsupported_keys(self):
        with self.assertRaises(KeyError):
            dk.experiment("paper-u5", no_such_key=1)
        with self.assertRaises(NotImplementedError):
            dk.experiment("poly-lognormal")


class Errors(unittest.TestCase):
    def test_a_refused_definition_names_its_field(self):
        with self.assertRaises(dk.DemError) as e:
            dk.World(ck=-1.0)
        self.assertEqual(e.exception.field, "disc.ck")
        self.assertIn("must be", str(e.exception))
        with self.assertRaises(KeyError):
            dk.World(no_such_parameter=1)
        with self.assertRaises(ValueError):
            dk.World(friction_law="no_such_law")

    def test_a_refused_call_raises_and_changes_nothing(self):
        w = dk.World(capacities={"max_discs": 4, "max_pairs": 16, "max_cells": 4})
        for k in range(4):
            w.add_disc(2.0 + 3 * k, 5.0)
        h = w.state_hash()
        with self.assertRaises(dk.DemError) as e:
            w.add_disc(15.0, 15.0)
        self.assertEqual(e.exception.status, 5)  # DEM_ERR_CAPACITY
        self.assertEqual(w.state_hash(), h)
        with self.assertRaises(dk.DemError):
            w.add_disc(float("nan"), 1.0)


class Snapshots(unittest.TestCase):
    def test_round_trip_and_identical_continuation(self):
        w = dk.World(friction_law="rate_capped")
        w.fill_rsa()
        w.protocol_start(U=0.5)
        w.step(3000)
        snap = w.snapshot()
        v = dk.World.from_snapshot(snap)
        self.assertEqual(v.state_hash(), w.state_hash())
        self.assertEqual(v.snapshot(), snap)
        w.step(500)
        v.step(500)
        self.assertEqual(v.state_hash(), w.state_hash())
        with self.assertRaises(dk.DemError):
            dk.World.from_snapshot(snap[:-1])


class Arrays(unittest.TestCase):
    def test_discs_stresses_contacts_ledger(self):
        w = dk.World()
        w.fill_rsa()
        w.protocol_start(U=5.0)
        w.step(2000)
        discs, stress, contacts = w.discs(), w.stresses(), w.contacts()
        self.assertEqual(len(discs), 58)
        self.assertEqual(len(stress), 58)
        self.assertEqual(len(contacts), w.stats()["n_contacts"] + w.stats()["n_wall_contacts"])
        L = w.ledger()
        # The ledger's identity (dem.h): every field where the mirror says it is.
        books = L["w_walls"] - (L["e_kinetic"] + L["e_elastic"] - L["e_initial"]) - L["d_friction_dd"] - \
            L["d_friction_dw"] - L["d_viscous"]
        self.assertAlmostEqual(L["e_residual"], books, delta=1e-9 * L["w_walls"])
        self.assertGreater(L["d_friction_dd"], 0.0)
        if dk._np is not None:
            self.assertEqual(discs["x"].shape, (58,))
            self.assertTrue(((discs["x"] > 0) & (discs["x"] < 20)).all())
            self.assertTrue((contacts["fn"] >= 0).all())
        else:
            self.assertIn("x", discs[0])


class Fig7Example(unittest.TestCase):
    def test_example_writes_its_figure(self):
        try:
            import matplotlib  # noqa: F401
        except ImportError:
            self.skipTest("matplotlib not installed (make deps)")
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "fig7.png")
            ex = os.path.join(HERE, "..", "python", "examples", "fig7.py")
            subprocess.run([sys.executable, ex, "--shear-time", "2", "--out", out], check=True, capture_output=True,
                           env=dict(os.environ, MPLBACKEND="Agg"))
            self.assertGreater(os.path.getsize(out), 10000)


if __name__ == "__main__":
    unittest.main()
