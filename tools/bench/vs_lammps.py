#!/usr/bin/env python3
"""vs_lammps.py - demsim's kernel against LAMMPS, side by side on one core (make bench-vs-lammps).

    vs_lammps.py [--repeats 3] [--cases paper,lattice_1e3,...] [--scale 1] [--machine NAME] [--no-save]
    vs_lammps.py --snapshots DIR [--cases ...]   (only the prepared worlds, for cg_step)

Each case's state is made once by `demsim export-lammps` (the same discs, masses,
inertia, constants and walls on both sides, docs/lammps.md), then stepped the same
number of shear steps by

  LAMMPS   `lmp -in in.demsim` on one process (no dump, thermo only at the end): its
           "Loop time" (forces, neighbours, integration, no set-up);
  demsim   the kernel through its C ABI (python/demkernel, one dem_step_joined(w, N)
           call, the world restored from a snapshot and stepped once, untimed, each
           time: that step builds the near-pair list, as LAMMPS's set-up builds its
           neighbour list outside its loop time): the stepping time. dem_step_joined
           gives dem_step's bits (checked here: the two state hashes must agree) and
           tests its list after the kick, as LAMMPS does; dem_step (one call too) is
           timed beside it, its ratio in the CSV's ratio_dem_step column.

Repeats alternate LAMMPS and demsim case by case; each figure is the minimum of the
repeats. Both run pinned to one core (--cpu, default the last): the cores of a VM differ. Cases:

  paper        exp=paper-sign-u5 cv_rot=0 at its shear start: the paper's 58 discs in
               four walls after consolidation and rest, coulomb (rotational damping off
               on both sides: fix viscous has none)
  lattice_1eK  a dense near-hexagonal packing (every disc touching six, overlaps about
               0.02), x periodic, belts at +-5, as tools/lammps_compare/speed.py

Prints a table and writes tools/bench/results/vs_lammps_<machine>.csv (header
case,n_discs,steps,lammps_ns_per_disc_step,demsim_ns_per_disc_step,ratio, then the
raw times) and, with matplotlib, vs_lammps_<machine>.png (ns per disc-step against N).
"""
import argparse
import csv
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "python"))
import demkernel as dk  # noqa: E402

HEADER = ["case", "n_discs", "steps", "lammps_ns_per_disc_step", "demsim_ns_per_disc_step", "ratio"]
# Steps per case: about a second of LAMMPS each on this machine kind.
CASES = {
    "paper": dict(n=58, steps=100000),
    "lattice_1e3": dict(n=1000, steps=5000),
    "lattice_1e4": dict(n=10000, steps=500),
    "lattice_1e5": dict(n=100000, steps=50),
    "lattice_1e6": dict(n=1000000, steps=10),
}


def fail(msg):
    sys.stderr.write("vs_lammps.py: %s\n" % msg)
    sys.exit(2)


def machine_name():
    """As tools/bench/save_results.sh names machines (lscpu's model, the AMD Zen
    generation when the model name has no number)."""
    info = {}
    out = subprocess.run(["lscpu"], stdout=subprocess.PIPE, universal_newlines=True).stdout
    for line in out.split("\n"):
        if ":" in line:
            k, v = line.split(":", 1)
            info[k.strip()] = v.strip()
    model = info.get("Model name", "unknown cpu")
    slug = re.sub(r"\((R|TM|r|tm)\)", "", model)
    slug = re.sub(r" CPU @.*| @.*", "", slug)
    slug = re.sub(r"[0-9]+-Core Processor| Processor", "", slug)
    slug = re.sub(r"[^a-z0-9]+", "-", slug.lower()).strip("-")
    if info.get("Vendor ID") == "AuthenticAMD" and not re.search(r"[0-9]", model):
        fam, mod = info.get("CPU family", ""), int(info.get("Model", "0") or 0)
        slug += {"23": "-zen2" if mod >= 48 else "-zen1", "25": "-zen3-4", "26": "-zen5"}.get(fam, "")
    return slug or "unknown-cpu"


def lattice_csv(path, n):
    """speed.py's packing with about n discs: cols x rows, period 1.98 cols."""
    cols = max(4, int(round(math.sqrt(n / 1.15))))
    sp, y0 = 1.98, 0.99
    W = sp * cols
    rows = int(math.ceil((W - 2 * y0) / 1.72)) + 1
    dy = (W - 2 * y0) / (rows - 1)
    rng = random.Random(7)
    with open(path, "w") as fp:
        fp.write("x,y,r,m\n")
        for j in range(rows):
            for i in range(cols):
                x = (i + 0.5 * (j % 2) + 0.25) * sp + rng.uniform(-0.005, 0.005)
                y = y0 + j * dy + (rng.uniform(-0.005, 0.005) if 0 < j < rows - 1 else 0.0)
                fp.write("%r,%r,1,1\n" % (x % W, y))
    return W, cols * rows


def export(demsim, name, work, steps):
    deck = os.path.join(work, name)
    shutil.rmtree(deck, ignore_errors=True)
    if name == "paper":
        keys = ["exp=paper-sign-u5", "cv_rot=0"]
    else:
        init = os.path.join(work, name + ".csv")
        W, _ = lattice_csv(init, CASES[name]["n"])
        keys = ["init=" + init, "periodic_x=1", "box0=%r" % W, "box1=%r" % W, "rest_max_time=0", "at=now",
                "cv_rot=0", "skin=0.2"]
    p = subprocess.run([demsim, "export-lammps", deck] + keys + ["steps=%d" % steps], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, universal_newlines=True)
    if p.returncode:
        fail("export-lammps %s: %s" % (name, p.stderr[-500:]))
    # The deck without its dump, thermo only at the end.
    path = os.path.join(deck, "in.demsim")
    lines = []
    for line in open(path).read().split("\n"):
        if line.startswith("dump"):
            continue
        if line.startswith("thermo ") or line.startswith("thermo\t") or re.match(r"thermo\s+\d+$", line):
            line = "thermo          %d" % steps
        lines.append(line)
    with open(path, "w") as fp:
        fp.write("\n".join(lines))
    return deck


def demsim_world(deck):
    """The exported state as a kernel world: state.csv's discs, the deck's walls and
    constants, shearing from the first step (rest_max_time = 0)."""
    text = open(os.path.join(deck, "in.demsim")).read()
    data = open(os.path.join(deck, "data.demsim")).read()
    xlo, xhi = map(float, re.search(r"^(\S+) (\S+) xlo xhi", data, re.M).groups())
    ylo, yhi = map(float, re.search(r"^(\S+) (\S+) ylo yhi", data, re.M).groups())
    periodic = re.search(r"^boundary\s+p", text, re.M) is not None
    pair = re.search(r"^pair_style\s+gran/hooke/history (\S+) (\S+) \S+ \S+ (\S+) 0", text, re.M).groups()
    dt = float(re.search(r"^timestep\s+(\S+)", text, re.M).group(1))
    cv = re.search(r"^fix\s+visc all viscous (\S+)", text, re.M)
    U = re.search(r"yplane \S+ NULL shear x (\S+)", text)
    with open(os.path.join(deck, "state.csv")) as fp:
        rows = list(csv.DictReader(fp))
    w = dk.World(max_discs=len(rows), dt=dt, cn=float(pair[0]), cs=float(pair[1]), ck=float(pair[2]),
                 cv=float(cv.group(1)) if cv else 0.0, cv_rot=0.0, periodic_x=1 if periodic else 0,
                 box_left=xlo, box_right=xhi, box_bottom=ylo, box_top=yhi, skin=0.2)
    for r in rows:
        w.add_disc(float(r["x"]), float(r["y"]), r=float(r["r"]), m=float(r["m"]), inertia=float(r["I"]),
                   vx=float(r["vx"]), vy=float(r["vy"]), omega=float(r["omega"]))
    w.protocol_start(target_width=xhi - xlo, target_height=yhi - ylo, rest_max_time=0.0,
                     U=float(U.group(1)) if U else 0.0)
    if w.phase != "shear":
        fail("the demsim world is not shearing")
    return w, len(rows)


def time_lammps(lmp, deck, steps):
    env = dict(os.environ, OMP_NUM_THREADS="1")
    t0 = time.perf_counter()
    p = subprocess.run([lmp, "-in", "in.demsim", "-log", "log.lammps", "-screen", "none", "-nocite"], cwd=deck,
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    t1 = time.perf_counter()
    if p.returncode:
        fail("lmp in %s: %s" % (deck, (p.stderr or p.stdout)[-500:]))
    log = open(os.path.join(deck, "log.lammps")).read()
    m = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", log)
    if not m or int(m.group(3)) != steps:
        fail("no loop time for %d steps in %s/log.lammps" % (steps, deck))
    return float(m.group(1)), t1 - t0, int(m.group(4))


def time_demsim(blob, steps, joined):
    # One step first, untimed: it builds the near-pair list, as LAMMPS's set-up (outside
    # its loop time) builds its neighbour list and computes the first forces.
    w = dk.World.from_snapshot(blob)
    w.step(1)
    t0 = time.perf_counter()
    w.step(steps, joined=joined)
    t1 = time.perf_counter()
    return t1 - t0, w


def figure(rows, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("no matplotlib: no figure (make deps)")
        return
    lat = [r for r in rows if r["case"] != "paper"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.loglog([r["n_discs"] for r in lat], [r["lammps_ns_per_disc_step"] for r in lat], "o-", label="LAMMPS (1 process)")
    ax.loglog([r["n_discs"] for r in lat], [r["demsim_ns_per_disc_step"] for r in lat], "s-", label="demsim kernel")
    for r in rows:
        if r["case"] == "paper":
            ax.loglog([r["n_discs"]], [r["lammps_ns_per_disc_step"]], "o", color="C0", mfc="none")
            ax.loglog([r["n_discs"]], [r["demsim_ns_per_disc_step"]], "s", color="C1", mfc="none")
            ax.annotate("paper (58 discs, walls)", (r["n_discs"], r["lammps_ns_per_disc_step"]),
                        textcoords="offset points", xytext=(6, 4), fontsize=8)
    ax.set_xlabel("discs")
    ax.set_ylabel("ns per disc-step (min of repeats)")
    ax.set_title("sheared packings, one core, side by side")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print("figure: %s" % os.path.relpath(path, REPO))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--demsim", default=os.path.join(REPO, "build", "demsim"))
    ap.add_argument("--lmp", default=shutil.which("lmp") or "lmp")
    ap.add_argument("--work", default=os.path.join(REPO, "build", "vs_lammps"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--scale", type=float, default=1.0, help="multiply every case's steps")
    ap.add_argument("--machine", default=None)
    ap.add_argument("--no-save", action="store_true")
    ap.add_argument("--cpu", type=int, default=None, help="the core both programs run on (default: the last)")
    ap.add_argument("--snapshots", default=None, metavar="DIR",
                    help="only write each case's prepared world as DIR/vs_<case>.snap (for cg_step; no lmp)")
    a = ap.parse_args()
    # Both programs on one core: the cores of a VM of this kind can differ by 1.4x
    # (BM_Step/paper_60 measured 1390-1425 ns on one, 970-1170 on the other), and a
    # ratio across cores would measure them, not the programs. lmp inherits it.
    cpu = a.cpu if a.cpu is not None else max(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    if not a.snapshots and not shutil.which(a.lmp):
        fail("no lmp (make deps installs Debian's lammps)")
    a.demsim = os.path.abspath(a.demsim)
    os.makedirs(a.work, exist_ok=True)
    names = [c for c in a.cases.split(",") if c]
    for c in names:
        if c not in CASES:
            fail("unknown case %s (%s)" % (c, ", ".join(CASES)))
    prepared = {}
    for c in names:
        steps = max(1, int(round(CASES[c]["steps"] * a.scale)))
        deck = export(a.demsim, c, a.work, steps)
        w, n = demsim_world(deck)
        prepared[c] = dict(deck=deck, steps=steps, n=n, blob=w.snapshot())
        del w
    if a.snapshots:
        os.makedirs(a.snapshots, exist_ok=True)
        for c in names:
            path = os.path.join(a.snapshots, "vs_%s.snap" % c)
            with open(path + ".tmp", "wb") as f:
                f.write(prepared[c]["blob"])
            os.replace(path + ".tmp", path)
            print("%s: %d discs, %d bytes" % (path, prepared[c]["n"], len(prepared[c]["blob"])))
        return
    best = {c: dict(lmp=float("inf"), lmp_proc=float("inf"), dem=float("inf"), plain=float("inf")) for c in names}
    for rep in range(a.repeats):
        for c in names:
            p = prepared[c]
            loop, proc, atoms = time_lammps(a.lmp, p["deck"], p["steps"])
            if atoms != p["n"]:
                fail("%s: LAMMPS ended with %d discs, not %d" % (c, atoms, p["n"]))
            dem, w = time_demsim(p["blob"], p["steps"], True)
            if w.disc_count != p["n"]:
                fail("%s: the kernel has %d discs" % (c, w.disc_count))
            hj = w.state_hash()
            del w
            plain, w = time_demsim(p["blob"], p["steps"], False)
            if w.state_hash() != hj:
                fail("%s: dem_step_joined and dem_step give different states" % c)
            del w
            b = best[c]
            b["lmp"], b["lmp_proc"], b["dem"] = min(b["lmp"], loop), min(b["lmp_proc"], proc), min(b["dem"], dem)
            b["plain"] = min(b["plain"], plain)
            sys.stderr.write("repeat %d %-12s lammps loop %.3f s  demsim %.3f s (dem_step %.3f s)\n" %
                             (rep + 1, c, loop, dem, plain))
    rows = []
    for c in names:
        p, b = prepared[c], best[c]
        ds = p["n"] * p["steps"]
        lns, dns = b["lmp"] / ds * 1e9, b["dem"] / ds * 1e9
        rows.append(dict(case=c, n_discs=p["n"], steps=p["steps"], lammps_ns_per_disc_step=lns,
                         demsim_ns_per_disc_step=dns, ratio=lns / dns, lammps_loop_s=b["lmp"],
                         lammps_process_s=b["lmp_proc"], demsim_step_s=b["dem"],
                         demsim_dem_step_s=b["plain"], ratio_dem_step=b["lmp"] / b["plain"]))
    ver = re.search(r"LAMMPS \(([^)]*)\)", open(os.path.join(prepared[names[0]]["deck"], "log.lammps")).read())
    print("LAMMPS %s, 1 process, against the demsim kernel (dem_step_joined; dem_step beside it), min of %d "
          "alternated repeats, both on cpu %d" % (ver.group(1) if ver else "?", a.repeats, cpu))
    print("%-12s %9s %7s %12s %12s %7s %14s" % ("case", "discs", "steps", "lammps ns", "demsim ns", "ratio",
                                                "dem_step ratio"))
    for r in rows:
        print("%-12s %9d %7d %12.1f %12.1f %7.2f %14.2f" % (r["case"], r["n_discs"], r["steps"],
                                                          r["lammps_ns_per_disc_step"], r["demsim_ns_per_disc_step"],
                                                          r["ratio"], r["ratio_dem_step"]))
    print("load average: %s" % open("/proc/loadavg").read().strip())
    if a.no_save:
        return 0
    name = a.machine or machine_name()
    out = os.path.join(REPO, "tools", "bench", "results", "vs_lammps_%s.csv" % name)
    cols = HEADER + ["lammps_loop_s", "lammps_process_s", "demsim_step_s", "demsim_dem_step_s", "ratio_dem_step"]
    with open(out, "w") as fp:
        wr = csv.writer(fp, lineterminator="\n")
        wr.writerow(cols)
        for r in rows:
            wr.writerow([r[k] if isinstance(r[k], (str, int)) else "%.4g" % r[k] for k in cols])
    print("results: %s" % os.path.relpath(out, REPO))
    figure(rows, out[:-4] + ".png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
