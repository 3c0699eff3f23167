#!/usr/bin/env python3
"""speed.py - LAMMPS's own speed on one core for a dense sheared packing (ns per disc-step).

    speed.py [--cols 100] [--rows 115] [--steps 1000] [--demsim PATH] [--lmp PATH] [--work DIR]

The packing: a near-hexagonal lattice of radius-1 discs, mass 1, x periodic with
period 1.98 * cols, spacing 1.98 along x (overlap 0.02) and rows spaced so that the
bottom and top rows press on walls at y = 0 and y = period with overlap 0.01 (every
disc touches its six neighbours), positions jittered by +-0.005 (fixed seed). Shear:
bottom wall belt +U, top -U, U = 5 (--U); cn = cs = 1e4, ck = 0.5, cv = 10 (LAMMPS:
fix viscous, translation only; demsim is given cv_rot = 0 to match), dt = 1e-3.

LAMMPS: pair gran/hooke/history + fix wall/gran hooke/history (yplane, shear x),
fix nve/sphere disc, fix enforce2d, neighbor 0.2 bin, every 1 check yes. Its time is
its own "Loop time" (force, neighbor, integration, no output). demsim runs the same
discs (periodic_x=1, box0 = box1 = period: rest phase for 0.5 dt, then shear for the
same number of steps, output only at the end); its time is wall-clock for the whole
process, so it includes reading the file and building the world.
"""
import argparse
import os
import random
import re
import resource
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cols", type=int, default=100)
    ap.add_argument("--rows", type=int, default=115)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--U", type=float, default=5.0)
    ap.add_argument("--demsim", default=os.path.join(ROOT, "build", "demsim"))
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "lammps_compare", "speed"))
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    rng = random.Random(7)
    sp, r = 1.98, 1.0
    W = sp * a.cols
    y0 = r - 0.01
    dy = (W - 2 * y0) / (a.rows - 1)
    discs = []
    for j in range(a.rows):
        for i in range(a.cols):
            x = (i + 0.5 * (j % 2) + 0.25) * sp + rng.uniform(-0.005, 0.005)
            y = y0 + j * dy + (rng.uniform(-0.005, 0.005) if 0 < j < a.rows - 1 else 0.0)
            discs.append((x % W, y))
    n = len(discs)
    dt, U, steps = 1e-3, a.U, a.steps
    with open(os.path.join(a.work, "init.csv"), "w") as fp:
        fp.write("x,y,r,m\n")
        for x, y in discs:
            fp.write("%r,%r,1,1\n" % (x, y))
    with open(os.path.join(a.work, "lmp.data"), "w") as fp:
        fp.write("speed packing\n\n%d atoms\n1 atom types\n0 %r xlo xhi\n0 %r ylo yhi\n"
                 "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n" % (n, W, W))
        for k, (x, y) in enumerate(discs):
            fp.write("%d 1 2.0 1.0 %r %r 0.0\n" % (k + 1, x, y))
    kw = "hooke/history 1e4 1e4 0.0 0.0 0.5 0"
    with open(os.path.join(a.work, "in.lmp"), "w") as fp:
        fp.write("""units lj
dimension 2
atom_style sphere
boundary p f p
comm_modify vel yes
read_data lmp.data
set type 1 mass 1.0
pair_style gran/hooke/history 1e4 1e4 0.0 0.0 0.5 0
pair_coeff * *
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
timestep %r
fix integ all nve/sphere disc
fix wbottom all wall/gran %s yplane 0.0 NULL shear x %r
fix wtop all wall/gran %s yplane NULL %r shear x %r
fix visc all viscous 10.0
fix twod all enforce2d
thermo %d
thermo_style custom step atoms ke
run %d
""" % (dt, kw, U, kw, W, -U, steps, steps))
    env = dict(os.environ, OMP_NUM_THREADS="1")
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([a.lmp, "-in", "in.lmp", "-log", "lmp.log", "-screen", "none", "-nocite"],
                       cwd=a.work, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode:
        sys.stderr.write(p.stderr)
        return 2
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    lmp_cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
    log = open(os.path.join(a.work, "lmp.log")).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    loop = float(m.group(1))
    natoms = int(m.group(4))
    neigh = re.search(r"^Neigh\s*\|.*\|\s*([0-9.]+)\s*$", log, re.M)
    pairt = re.search(r"^Pair\s*\|.*\|\s*([0-9.]+)\s*$", log, re.M)
    modt = re.search(r"^Modify\s*\|.*\|\s*([0-9.]+)\s*$", log, re.M)
    cpu = re.search(r"([0-9.]+)% CPU use", log)
    ndn = re.search(r"Dangerous builds = (\d+)", log)
    nb = re.search(r"Neighbor list builds = (\d+)", log)
    print("LAMMPS %s, 1 proc, %d discs, %d steps: loop %.2f s wall = %.0f ns per disc-step; "
          "process CPU time %.2f s = %.0f ns per disc-step (start-up included) "
          "(pair %s%%, neigh %s%%, fixes %s%%; %s neighbor builds, %s dangerous; LAMMPS saw %s%% CPU)" %
          (re.search(r"LAMMPS \(([^)]*)\)", log).group(1), natoms, steps, loop, loop / (natoms * steps) * 1e9,
           lmp_cpu, lmp_cpu / (natoms * steps) * 1e9,
           pairt.group(1) if pairt else "?", neigh.group(1) if neigh else "?",
           modt.group(1) if modt else "?", nb.group(1) if nb else "?", ndn.group(1) if ndn else "?",
           cpu.group(1) if cpu else "?"))
    if natoms != n:
        sys.stderr.write("LAMMPS lost discs\n")
        return 2
    args = [a.demsim, "run", "init=init.csv", "periodic_x=1", "box0=%r" % W, "box1=%r" % W,
            "dt=%r" % dt, "cv=10", "cv_rot=0", "U=%r" % U, "rest_speed=0",
            "rest_max_time=%r" % (0.5 * dt), "shear_time=%r" % ((steps - 1.5) * dt),
            "output_every=%d" % (10 * steps)]
    ru0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(args, cwd=a.work, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t1 = time.perf_counter()
    ru1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    dem_cpu = (ru1.ru_utime + ru1.ru_stime) - (ru0.ru_utime + ru0.ru_stime)
    if p.returncode:
        sys.stderr.write(p.stderr)
        return 2
    last = p.stdout.strip().split("\n")[-1].split(",")
    ns = int(last[0])
    print("demsim (same discs, same machine, start-up included): %d steps, wall %.2f s = %.0f ns per "
          "disc-step, CPU time %.2f s = %.0f ns per disc-step (end: %s contacts, %s wall contacts)" %
          (ns, t1 - t0, (t1 - t0) / (n * ns) * 1e9, dem_cpu, dem_cpu / (n * ns) * 1e9, last[4], last[5]))
    print("load average: %s" % open("/proc/loadavg").read().strip())
    return 0


if __name__ == "__main__":
    sys.exit(main())
