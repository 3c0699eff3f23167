#!/usr/bin/env python3
"""check.py - the deck of `demsim export-lammps`, run by LAMMPS, against demsim.

    check.py [--demsim BUILD/demsim] [--lmp lmp] [--work DIR] [--steps N] [--np 2]
    check.py --lattice N [--np 2] [--steps 10]   # a periodic lattice of N discs

The paper's experiment at U = 5 (exp=paper-sign-u5, cv_rot=0: fix viscous damps
translation only) is built, consolidated and rested by demsim and exported at the start
of its shear. Then, over the first N steps (1000) of shear, output every 20:

  lmp          the deck, run serially and with mpirun -np 2: the two agree to round-off;
  mirror       demsim from the exported state, i.e. without tangential history (a data
               file cannot carry it): demsim run init=state.csv rest_max_time=0 in the
               same box. LAMMPS against it differs by one known convention only, how the
               tangential history of a turning contact is carried (LAMMPS projects and
               shortens it, demsim keeps its length: tools/lammps_compare/README.md).
               tools/lammps_compare/ref.py, a plain-Python model with a switch for that
               rule, attributes it: demsim against ref(rotate) and LAMMPS against
               ref(project) must agree to round-off, so demsim - LAMMPS is the rule's
               term to the last digits (printed);
  continuation demsim's own run, history kept: what the export loses (printed).

Velocities are compared at half steps (LAMMPS's v(n) - dt/2 f(n)/m, as lcmp.py). The
lattice case checks that a million discs export and run under mpirun with none lost.
Exit 0 when every check passes, 1 on a disagreement, 2 on a setup error; without lmp it
says so and exits 0 (make deps installs Debian's lammps and openmpi-bin).
"""
import argparse
import csv
import math
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "tools", "lammps_compare"))
import lcmp  # noqa: E402  (the dump and disc-file readers, half_step, compare)

EXP = ["exp=paper-sign-u5", "cv_rot=0"]
EVERY = 20
# The same program under another process count, and each program against ref.py with the
# tangential rule it uses: round-off, grown by the chaos of a dense sheared packing over
# 1000 steps (measured: 4.5e-13 / 2.5e-11 / 2.5e-11 at most).
TOL_ROUND = dict(x=1e-9, v=1e-8, w=1e-8)


def fail(msg, code=2):
    sys.stderr.write("check.py: %s\n" % msg)
    sys.exit(code)


def run(cmd, cwd, what, capture=False):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    if p.returncode != 0:
        fail("%s failed (%d): %s\n%s" % (what, p.returncode, " ".join(cmd), (p.stderr or p.stdout)[-2000:]))
    return p.stdout if capture else None


def mpirun(np_):
    # --oversubscribe: a machine with fewer cores than processes still runs them.
    cmd = ["mpirun", "--oversubscribe", "-np", str(np_)]
    if os.geteuid() == 0:
        cmd.insert(1, "--allow-run-as-root")
    return cmd


def read_box(data_path):
    box = {}
    with open(data_path) as fp:
        for line in fp:
            parts = line.split()
            if len(parts) == 4 and parts[2] in ("xlo", "ylo"):
                box[parts[2]] = (float(parts[0]), float(parts[1]))
            if line.startswith("Atoms"):
                break
    return box["xlo"][0], box["ylo"][0]


def run_lmp(lmp, deck, work, np_):
    os.makedirs(work, exist_ok=True)
    for f in os.listdir(deck):
        if f.endswith(".demsim"):
            shutil.copy(os.path.join(deck, f), work)
    cmd = ([] if np_ == 1 else mpirun(np_)) + [lmp, "-in", "in.demsim", "-log", "log.lammps", "-screen", "none", "-nocite"]
    run(cmd, work, "lmp (np %d)" % np_)
    return lcmp.read_lammps_dump(os.path.join(work, "discs.dump"))


def shifted(rows, x0, y0):
    return {s: [(x - x0, y - y0, vx, vy, w) for (x, y, vx, vy, w) in v] for s, v in rows.items()}


def fmt_worst(w):
    return "|dx| %.2e  |dv| %.2e  |dw| %.2e" % (w["x"][0], w["v"][0], w["w"][0])


def within(w, tol):
    return all(w[k][0] <= tol[k] for k in ("x", "v", "w"))


def paper(args):
    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    deck = os.path.join(work, "deck")
    os.makedirs(work)
    n = args.steps
    run([args.demsim, "export-lammps", deck] + EXP + ["steps=%d" % n], work, "demsim export-lammps")
    x0, y0 = read_box(os.path.join(deck, "data.demsim"))
    with open(os.path.join(deck, "in.demsim")) as fp:
        first = fp.readline()
    step0 = int(first.split("from step ")[1].split()[0])
    with open(os.path.join(deck, "state.csv")) as fp:
        state = list(csv.DictReader(fp))
    discs = [dict(m=float(r["m"]), r=float(r["r"])) for r in state]
    dt = 1e-3
    # The box as demsim's run builds it: [0, L]^2 (box0 = box1 = L), the discs shifted by
    # the box corner (exact: x0 is a multiple of every x's ulp and 0 <= x - x0 <= x).
    xs = [float(r["x"]) for r in state]
    side = 14.0
    init = os.path.join(work, "init.csv")
    with open(init, "w") as fp:
        fp.write("x,y,r,m,I,vx,vy,omega\n")
        for r in state:
            fp.write("%r,%r,%s,%s,%s,%s,%s,%s\n" % (float(r["x"]) - x0, float(r["y"]) - y0, r["r"], r["m"], r["I"],
                                                  r["vx"], r["vy"], r["omega"]))
    if not all(x0 < x < x0 + side for x in xs):
        fail("the exported discs are not in the paper's 14 x 14 box")
    mirror_csv = os.path.join(work, "mirror.csv")
    run([args.demsim, "run"] + EXP + ["init=" + init, "box0=14", "box1=14", "rest_max_time=0",
                                      "shear_time=%r" % ((n - 0.5) * dt), "output_every=%d" % EVERY,
                                      "discs=" + mirror_csv, "series=" + os.path.join(work, "mirror_series.csv")],
        work, "demsim mirror run")
    mirror = lcmp.read_demsim(mirror_csv)
    # The continuation with its history: every other step from the start, the rows at
    # step0 + 20 k kept (step0 is even: paper-sign-u5's shear starts on step 14306).
    cont_csv = os.path.join(work, "continuation.csv")
    run([args.demsim, "run"] + EXP + ["shear_time=%r" % ((n + 0.5) * dt), "output_every=2", "discs=" + cont_csv,
                                      "series=" + os.path.join(work, "continuation_series.csv")],
        work, "demsim continuation")
    cont = {}
    with open(cont_csv) as fp:
        for row in csv.DictReader(fp):
            k = int(row["step"]) - step0
            if 0 <= k <= n and k % EVERY == 0:
                cont.setdefault(k, []).append((int(row["id"]), float(row["x"]) - x0, float(row["y"]) - y0,
                                               float(row["vx"]), float(row["vy"]), float(row["omega"])))
    cont = {k: [t[1:] for t in sorted(v)] for k, v in cont.items()}

    runs = {1: shifted(lcmp.half_step(run_lmp(args.lmp, deck, os.path.join(work, "np1"), 1), discs, dt), x0, y0)}
    if args.np > 1:
        runs[args.np] = shifted(lcmp.half_step(run_lmp(args.lmp, deck, os.path.join(work, "np%d" % args.np), args.np),
                                               discs, dt), x0, y0)
    steps = list(range(0, n + 1, EVERY))
    for name, rows in list(runs.items()) + [("mirror", mirror), ("continuation", cont)]:
        if sorted(rows) != steps or any(len(rows[s]) != len(discs) for s in steps):
            fail("%s: output steps or disc counts do not line up" % name)
    ok = True
    print("paper-sign-u5 exported at step %d (shear start), %d discs, %d steps of shear, dt %g" %
          (step0, len(discs), n, dt))
    # The difference itself (step 0: the same positions; LAMMPS's velocities there are v(0)).
    for npr, lam in runs.items():
        w = lcmp.compare(mirror, lam, steps)
        if not w["x"][0] > 0:
            ok = False
            print("FAIL lmp (np %d) vs demsim: identical, so the two rules were not both exercised" % npr)
        print("info lmp (np %d) vs demsim from the same state: %s" % (npr, fmt_worst(w)))
    if args.np > 1:
        w = lcmp.compare(runs[1], runs[args.np], steps)
        good = within(w, TOL_ROUND)
        ok = ok and good
        print("%-4s lmp np 1 vs np %d: %s" % ("ok" if good else "FAIL", args.np, fmt_worst(w)))
    w = lcmp.compare(cont, mirror, steps)
    print("info demsim with its history vs without (what the export loses): %s" % fmt_worst(w))
    w = lcmp.compare(cont, runs[1], steps)
    print("info demsim with its history vs lmp: %s" % fmt_worst(w))
    refs = {}
    for mode in ("rotate", "project"):
        out = os.path.join(work, "ref_%s.csv" % mode)
        run([sys.executable, os.path.join(REPO, "tools", "lammps_compare", "ref.py"), "--history", mode, init, "14",
             repr(dt), str(n), str(EVERY), "belt1", "5", "1e4", "1e4", "0.5", "10", out], work, "ref.py")
        refs[mode] = lcmp.read_demsim(out)
    for label, a, b in (("demsim vs ref(rotate)", mirror, refs["rotate"]),
                        ("lmp vs ref(project)", runs[1], refs["project"])):
        w = lcmp.compare(a, b, steps)
        good = within(w, TOL_ROUND)
        ok = ok and good
        print("%-4s %s: %s" % ("ok" if good else "FAIL", label, fmt_worst(w)))
    w = lcmp.compare(mirror, refs["project"], steps)
    print("info demsim vs ref(project), the rule alone: %s" % fmt_worst(w))
    return 0 if ok else 1


def lattice(args):
    """N discs on a square lattice in a periodic strip, belts at +-U: exported as built
    (at=now) and run by LAMMPS for a few steps under mpirun."""
    work = os.path.abspath(args.work)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    # A square: 'side' rows of 'side' discs (the last row may be short), period and
    # height side * spacing, the box already the consolidation target, so rest_max_time=0
    # starts the shear at once and the deck shears.
    side = int(math.ceil(math.sqrt(args.lattice)))
    init = os.path.join(work, "lattice.csv")
    spacing = 1.99  # diameter 2: neighbours overlap by 0.01
    with open(init, "w") as fp:
        fp.write("x,y,r\n")
        for k in range(args.lattice):
            fp.write("%r,%r,1\n" % (1.0 + (k % side) * spacing, 1.0 + (k // side) * spacing))
    period = side * spacing
    deck = os.path.join(work, "deck")
    keys = ["init=" + init, "periodic_x=1", "box0=%r" % period, "box1=%r" % period, "rest_max_time=0", "at=now",
            "steps=%d" % args.steps]
    run([args.demsim, "export-lammps", deck] + keys, work, "demsim export-lammps (lattice)")
    lmp_dir = os.path.join(work, "np%d" % args.np)
    os.makedirs(lmp_dir)
    for f in os.listdir(deck):
        if f.endswith(".demsim"):
            shutil.copy(os.path.join(deck, f), lmp_dir)
    with open(os.path.join(lmp_dir, "in.demsim")) as fp:
        text = fp.read()
    # No per-step dump of a million discs: only the thermo lines.
    text = "\n".join(l for l in text.split("\n") if not l.startswith("dump"))
    with open(os.path.join(lmp_dir, "in.demsim"), "w") as fp:
        fp.write(text)
    cmd = mpirun(args.np) + [args.lmp, "-in", "in.demsim", "-log", "log.lammps", "-screen", "none", "-nocite"]
    run(cmd, lmp_dir, "mpirun lmp (lattice)")
    atoms = None
    with open(os.path.join(lmp_dir, "log.lammps")) as fp:
        for line in fp:
            parts = line.split()
            if len(parts) == 4 and parts[0] == str(args.steps):
                atoms = int(parts[2])
    if atoms != args.lattice:
        print("FAIL lattice: %s discs at step %d, not %d" % (atoms, args.steps, args.lattice))
        return 1
    print("ok   lattice: %d discs exported (periodic x, at=now) and run %d steps by mpirun -np %d lmp, none lost" %
          (args.lattice, args.steps, args.np))
    return 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--demsim", default=os.path.join(REPO, "build", "demsim"))
    ap.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    ap.add_argument("--work", default=os.path.join(REPO, "build", "lammps_export"))
    ap.add_argument("--steps", type=int, default=None)
    ap.add_argument("--np", type=int, default=2)
    ap.add_argument("--lattice", type=int, default=0)
    args = ap.parse_args()
    args.demsim = os.path.abspath(args.demsim)  # the runs start in their work folders
    if not shutil.which(args.lmp):
        print("skip lammps export: no lmp (make deps installs Debian's lammps)")
        return 0
    if args.np > 1 and not shutil.which("mpirun"):
        fail("mpirun not found (make deps installs openmpi-bin)")
    if args.lattice:
        args.steps = args.steps or 10
        return lattice(args)
    args.steps = args.steps or 1000
    return paper(args)


if __name__ == "__main__":
    sys.exit(main())
