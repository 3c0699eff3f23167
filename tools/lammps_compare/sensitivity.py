#!/usr/bin/env python3
"""sensitivity.py - how large a difference a small mapping error makes.

    sensitivity.py [--lmp PATH]

Runs cases b, c and d as run.sh does, then re-runs LAMMPS only with one deliberate
change to its input and prints the worst differences from demsim (dt = 1e-3). Shows
that the tolerances of lcmp.py would catch each of these mistakes.
"""
import argparse
import os
import shutil
import subprocess
import sys

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import lcmp  # noqa: E402

TRIALS = [
    ("b_oblique_spin", "I = 0.4 m r^2 (no 'disc')", lambda t: t.replace("nve/sphere disc", "nve/sphere")),
    ("b_oblique_spin", "Kt = 2/7 Kn (NULL)",
     lambda t: t.replace("gran/hooke/history 10000.0 10000.0", "gran/hooke/history 10000.0 NULL")),
    ("b_oblique_spin", "xmu 0.45 instead of 0.5", lambda t: t.replace(" 0.5 0\n", " 0.45 0\n")),
    ("c_column_belts", "belt directions swapped",
     lambda t: t.replace("shear x 2.0", "shear x TMP").replace("shear x -2.0", "shear x 2.0")
     .replace("shear x TMP", "shear x -2.0")),
    ("c_column_belts", "cv 9.9 instead of 10", lambda t: t.replace("viscous 10.0", "viscous 9.9")),
    ("d_box16", "Kn 1.01e4 instead of 1e4",
     lambda t: t.replace("gran/hooke/history 10000.0", "gran/hooke/history 10100.0")),
]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--demsim", default=os.path.join(lcmp.ROOT, "build", "demsim"))
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--work", default=os.path.join(lcmp.ROOT, "build", "lammps_compare"))
    a = ap.parse_args()
    done = set()
    for case, label, edit in TRIALS:
        src = os.path.join(a.work, "%s_s1" % case)
        if case not in done:
            lcmp.run_case(case, 1.0, a.demsim, a.lmp, a.work)
            done.add(case)
        dst = os.path.join(a.work, "sensitivity", "%s_%d" % (case, TRIALS.index((case, label, edit))))
        shutil.rmtree(dst, ignore_errors=True)
        shutil.copytree(src, dst)
        path = os.path.join(dst, "in.lmp")
        text = open(path).read()
        changed = edit(text)
        assert changed != text, label
        open(path, "w").write(changed)
        subprocess.run([a.lmp, "-in", "in.lmp", "-log", "none", "-screen", "none", "-nocite"], cwd=dst, check=True)
        discs = lcmp.CASES[case]["discs"]
        dem = lcmp.read_demsim(os.path.join(dst, "dem_discs.csv"))
        lam = lcmp.half_step(lcmp.read_lammps_dump(os.path.join(dst, "lmp.dump")), discs, 1e-3)
        w = lcmp.compare(dem, lam, sorted(set(dem) & set(lam)))
        tol = lcmp.CASES[case]["tol"]
        caught = any(w[k][0] > tol[k] for k in ("x", "v", "w"))
        print("%-16s %-28s |dx|=%.2e |dv|=%.2e |dw|=%.2e  %s" %
              (case, label, w["x"][0], w["v"][0], w["w"][0], "caught" if caught else "NOT CAUGHT"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
