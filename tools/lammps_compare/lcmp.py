#!/usr/bin/env python3
"""lcmp.py - run one small case in demsim and in LAMMPS and compare trajectories.

    lcmp.py [--demsim PATH] [--lmp PATH] [--work DIR] [--scale S]... [--ref]
            [--naive-start] [--no-tol] [CASE...]       (no CASE: every case)
    lcmp.py --convergence [CASE...]                    (dt, dt/10, dt/100)
    lcmp.py --list

For every case: writes demsim's init CSV and LAMMPS's data file + input (from
in.template beside this file), runs both, and compares every output step:
positions, velocities and angular velocities. Exit status 1 if a case exceeds its
tolerance, 2 on a usage or run error. Standard library only.

--scale S divides dt by S and multiplies every step count by S (same physical
time, same output times): the convergence study of README.md.

Velocities: demsim stores v at half steps (central difference): after step n it
holds v(n - 1/2). LAMMPS's velocity Verlet prints v(n). The comparison reconstructs
LAMMPS's half-step velocity exactly, v(n - 1/2) = v(n) - dt/2 f(n)/m and
omega(n - 1/2) = omega(n) - dt/2 torque(n)/I, from the dumped forces and torques;
the raw difference |v_lmp(n) - v_dem(n)| (an O(dt) convention difference) is printed
beside it.
"""
import argparse
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


# ---- Cases ----------------------------------------------------------------------------
# Times are in steps of the base dt (1e-3); --scale multiplies them. Discs: x, y, r, m,
# vx, vy, omega (counter-clockwise positive). walls: "none" (no disc may touch a wall:
# LAMMPS gets no wall fixes, demsim's walls must stay untouched), "fixed" (four
# LAMMPS wall/gran planes, U = 0), "belt" (as fixed, bottom wall belt +U, top -U).
# tol: max allowed |dx|, |dv| (half-step reconstructed), |domega| over the run.

def _box16(drift=0.0):
    """16 discs, radii 0.5..0.8, in an 8 x 8 box, random velocities and spins (vx
    shifted by drift)."""
    import random
    rng = random.Random(12345)
    L = 8.0
    discs = []
    while len(discs) < 16:
        r = round(rng.uniform(0.5, 0.8), 3)
        x = round(rng.uniform(r + 0.05, L - r - 0.05), 4)
        y = round(rng.uniform(r + 0.05, L - r - 0.05), 4)
        if any((x - d["x"]) ** 2 + (y - d["y"]) ** 2 < (r + d["r"] + 0.02) ** 2 for d in discs):
            continue
        m = round(r * r, 6)  # same areal density
        discs.append(dict(x=x, y=y, r=r, m=m, vx=round(rng.uniform(-3, 3) + drift, 3),
                          vy=round(rng.uniform(-3, 3), 3), omega=round(rng.uniform(-5, 5), 3)))
    return discs


def _column():
    """Two discs stacked between the bottom and top walls, overlapping each other by
    0.04, each 1e-4 from its wall: they push apart onto the walls (after step 1)."""
    r, gap, ov = 1.0, 1e-4, 0.04
    y0 = r + gap
    y1 = y0 + 2 * r - ov
    L = y1 + r + gap
    xc = L / 2
    return L, [dict(x=xc, y=y0, r=r, m=1.0, vx=0.0, vy=0.0, omega=0.0),
               dict(x=xc + 0.01, y=y1, r=r, m=1.0, vx=0.0, vy=0.0, omega=0.0)]


_COLUMN_L, _COLUMN_DISCS = _column()

CASES = {
    "a1_headon_frictionless": dict(
        desc="two equal discs head-on, cs = ck = 0, no viscosity",
        box=20.0, walls="none", cn=1e4, cs=0.0, ck=0.0, cv=0.0, steps=200, every=1,
        discs=[dict(x=8.0, y=10.0, r=1.0, m=1.0, vx=1.0, vy=0.0, omega=0.0),
               dict(x=10.2, y=10.0, r=1.0, m=1.0, vx=-1.0, vy=0.0, omega=0.0)],
        tol=dict(x=1e-12, v=1e-10, w=1e-10)),
    "a2_headon_friction_viscous": dict(
        desc="unequal discs head-on on one line, friction on (no tangential motion), cv = 10",
        box=20.0, walls="none", cn=1e4, cs=1e4, ck=0.5, cv=10.0, steps=200, every=1,
        discs=[dict(x=8.0, y=10.0, r=1.0, m=1.0, vx=1.5, vy=0.0, omega=0.0),
               dict(x=9.7, y=10.0, r=0.6, m=0.36, vx=-1.0, vy=0.0, omega=0.0)],
        tol=dict(x=1e-12, v=1e-10, w=1e-10)),
    "a3_headon_hertz_frictionless": dict(
        desc="two equal discs head-on, normal_law=hertz (Fn = cn h^1.5), cs = ck = 0",
        box=20.0, walls="none", law="hertz", cn=1e4, cs=0.0, ck=0.0, cv=0.0, steps=200, every=1,
        discs=[dict(x=8.0, y=10.0, r=1.0, m=1.0, vx=1.0, vy=0.0, omega=0.0),
               dict(x=10.2, y=10.0, r=1.0, m=1.0, vx=-1.0, vy=0.0, omega=0.0)],
        tol=dict(x=1e-12, v=1e-10, w=1e-10)),
    "b_oblique_spin": dict(
        desc="oblique collision of unequal spinning discs: slides 10 steps, sticks 7, slides 2",
        box=20.0, walls="none", cn=1e4, cs=1e4, ck=0.5, cv=0.0, steps=200, every=1,
        discs=[dict(x=8.0, y=10.0, r=1.0, m=1.0, vx=1.0, vy=0.0, omega=2.0),
               dict(x=9.9, y=10.9, r=0.8, m=0.64, vx=-1.0, vy=-0.5, omega=2.0)],
        tol=dict(x=1e-5, v=1e-4, w=2e-4)),
    "c_column_belts": dict(
        desc="two discs pressed between belts (bottom +U, top -U, U = 2), four walls, cv = 10",
        box=_COLUMN_L, walls="belt", U=2.0, cn=1e4, cs=1e4, ck=0.5, cv=10.0, steps=600, every=2,
        discs=_COLUMN_DISCS,
        tol=dict(x=1e-5, v=1e-4, w=2e-4)),
    "d_box16": dict(
        desc="16 discs in an 8 x 8 box with fixed walls, friction, cv = 1",
        box=8.0, walls="fixed", cn=1e4, cs=1e4, ck=0.5, cv=1.0, steps=800, every=4,
        discs=_box16(),
        tol=dict(x=1e-5, v=1e-4, w=2e-4)),
    "f_periodic16_belts": dict(
        desc="the discs of d_box16 drifting at vx + 4, x periodic (period 8), belts U = 2, cv = 1",
        box=8.0, walls="belt", periodic=True, U=2.0, cn=1e4, cs=1e4, ck=0.5, cv=1.0, steps=800, every=4,
        discs=_box16(drift=4.0),
        tol=dict(x=1e-5, v=1e-4, w=2e-4)),
    # A known convention difference, shown, not a pass/fail comparison: a disc driven
    # through the left wall line. demsim's wall is a half-plane (h = r - x > r pushes
    # it back); LAMMPS's xplane is a plane (past the line the force points outward).
    "e_wall_crossing": dict(
        desc="EXPECTED TO DIFFER: a disc at 150 crosses the left wall line (half-plane vs plane)",
        box=20.0, walls="fixed", cn=1e4, cs=1e4, ck=0.5, cv=0.0, steps=60, every=1, expect="differ",
        discs=[dict(x=3.0, y=10.0, r=1.0, m=1.0, vx=-150.0, vy=0.0, omega=0.0)],
        tol=dict(x=1e-12, v=1e-10, w=1e-10)),
}


# demsim vs ref.py --history rotate, LAMMPS vs ref.py --history project (round-off)
REF_TOL = dict(x=1e-10, v=1e-9, w=1e-9)
NAIVE_START = False  # --naive-start: give LAMMPS the file's velocities as v(0)


def fmt(v):
    """Shortest round-trip text for a double."""
    return repr(float(v))


# ---- Start-up: demsim's initial velocity is its first half-step velocity ----------------
def initial_normal_forces(case):
    """Contact forces at t = 0 (normal only: every history is zero then)."""
    discs, cn, L = case["discs"], case["cn"], case["box"]
    f = [[0.0, 0.0] for _ in discs]
    for i in range(len(discs)):
        for j in range(i + 1, len(discs)):
            a, b = discs[i], discs[j]
            dx, dy = b["x"] - a["x"], b["y"] - a["y"]
            if case.get("periodic"):
                dx -= L * round(dx / L)
            d = math.hypot(dx, dy)
            h = a["r"] + b["r"] - d
            if h > 0:
                fx, fy = cn * h * dx / d, cn * h * dy / d  # force on j
                f[i][0] -= fx
                f[i][1] -= fy
                f[j][0] += fx
                f[j][1] += fy
    if case["walls"] != "none":
        for i, a in enumerate(discs):
            for h, k, s in ((a["r"] - a["x"], 0, 1), (a["r"] - (L - a["x"]), 0, -1),
                            (a["r"] - a["y"], 1, 1), (a["r"] - (L - a["y"]), 1, -1)):
                if h > 0 and not (k == 0 and case.get("periodic")):
                    f[i][k] += s * cn * h
    return f


def lammps_initial_velocity(case, dt):
    """demsim takes the file's v as v(1/2) (a = 0 before the first force pass);
    LAMMPS's first half kick is v(1/2) = v(0) + dt/2 (F_c(0) - cv v(0))/m, so
    v(0) = (v(1/2) - dt/2 F_c(0)/m) / (1 - cv dt/(2m)). No torque at t = 0."""
    if NAIVE_START:
        return [(d["vx"], d["vy"], d["omega"]) for d in case["discs"]]
    f = initial_normal_forces(case)
    out = []
    for d, fc in zip(case["discs"], f):
        m = d["m"]
        den = 1.0 - case["cv"] * dt / (2 * m)
        out.append(((d["vx"] - dt / 2 * fc[0] / m) / den,
                    (d["vy"] - dt / 2 * fc[1] / m) / den, d["omega"]))
    return out


# ---- Inputs ---------------------------------------------------------------------------
def write_inputs(case, name, work, dt, nsteps, every):
    L = case["box"]
    discs = case["discs"]
    os.makedirs(work, exist_ok=True)
    init = os.path.join(work, "init.csv")
    with open(init, "w") as fp:
        fp.write("x,y,r,m,I,vx,vy,omega\n")
        for d in discs:
            inertia = 0.5 * d["m"] * d["r"] ** 2
            fp.write(",".join(fmt(v) for v in (d["x"], d["y"], d["r"], d["m"], inertia,
                                               d["vx"], d["vy"], d["omega"])) + "\n")
    v0 = lammps_initial_velocity(case, dt)
    data = os.path.join(work, "lmp.data")
    with open(data, "w") as fp:
        fp.write("demsim comparison %s\n\n%d atoms\n1 atom types\n" % (name, len(discs)))
        fp.write("0 %s xlo xhi\n0 %s ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n" % (fmt(L), fmt(L)))
        for k, d in enumerate(discs):
            fp.write("%d 1 %s 1.0 %s %s 0.0\n" % (k + 1, fmt(2 * d["r"]), fmt(d["x"]), fmt(d["y"])))
        fp.write("\nVelocities\n\n")
        for k, (vx, vy, w) in enumerate(v0):
            fp.write("%d %s %s 0.0 0.0 0.0 %s\n" % (k + 1, fmt(vx), fmt(vy), fmt(w)))
    masses = "\n".join("set             atom %d mass %s" % (k + 1, fmt(d["m"]))
                       for k, d in enumerate(discs))
    kw = "hooke/history %s %s 0.0 0.0 %s 0" % (fmt(case["cn"]), fmt(case["cs"]), fmt(case["ck"]))
    pair, kn = "gran/hooke/history", case["cn"]
    if case.get("law", "linear") == "hertz":
        # LAMMPS: Fn = kn h sqrt(h Reff), Reff = ri rj/(ri + rj); Kt is scaled the same
        # way, which demsim's constant cs does not do: frictionless, equal radii only.
        rs = {d["r"] for d in discs}
        assert len(rs) == 1 and case["cs"] == 0 and case["walls"] == "none", "hertz mapping"
        r = rs.pop()
        pair, kn = "gran/hertz/history", case["cn"] / math.sqrt(r * r / (2 * r))
    walls = ""
    if case["walls"] != "none":
        U = case.get("U", 0.0) if case["walls"] == "belt" else 0.0
        sb = " shear x %s" % fmt(U) if U else ""
        st = " shear x %s" % fmt(-U) if U else ""
        walls = "\n".join(([] if case.get("periodic") else [
            "fix             wleft all wall/gran %s xplane 0.0 NULL" % kw,
            "fix             wright all wall/gran %s xplane NULL %s" % (kw, fmt(L))]) + [
            "fix             wbottom all wall/gran %s yplane 0.0 NULL%s" % (kw, sb),
            "fix             wtop all wall/gran %s yplane NULL %s%s" % (kw, fmt(L), st)])
    viscous = "fix             visc all viscous %s" % fmt(case["cv"]) if case["cv"] > 0 else ""
    rmax = max(d["r"] for d in discs)
    subs = dict(CASE=name, BOUNDARY="p f" if case.get("periodic") else "f f", DATA="lmp.data", MASSES=masses,
                PAIR=pair, CN=fmt(kn), CS=fmt(case["cs"]), CK=fmt(case["ck"]),
                SKIN=fmt(0.3 * rmax), DT=fmt(dt),
                LOST="ignore" if case.get("expect") == "differ" else "error", WALLS=walls, VISCOUS=viscous,
                NSTEPS=str(nsteps), EVERY=str(every), DUMP="lmp.dump")
    with open(os.path.join(HERE, "in.template")) as fp:
        text = fp.read()
    for k, v in subs.items():
        text = text.replace("@%s@" % k, v)
    with open(os.path.join(work, "in.lmp"), "w") as fp:
        fp.write(text)
    return init


def demsim_args(case, dt, nsteps, every, init):
    """Phases with box1 = box0: rest, then shear. Rest ends on rest_max_time
    (rest_speed = 0 never triggers); shear lasts shear_time. Half-step margins make
    the step counts exact."""
    L = case["box"]
    args = ["run", "init=" + init, "box0=" + fmt(L), "box1=" + fmt(L), "dt=" + fmt(dt),
            "cn=" + fmt(case["cn"]), "cs=" + fmt(case["cs"]), "ck=" + fmt(case["ck"]),
            "cv=" + fmt(case["cv"]), "cv_rot=0", "rest_speed=0",
            "normal_law=" + case.get("law", "linear"),
            "periodic_x=%d" % (1 if case.get("periodic") else 0),
            "output_every=%d" % every, "discs=dem_discs.csv"]
    if case["walls"] == "belt":
        # the belts start after the forces of step 1: the case must keep every disc
        # off the top and bottom walls at step 1 (checked in check_case).
        args += ["U=" + fmt(case["U"]), "rest_max_time=" + fmt(0.5 * dt),
                 "shear_time=" + fmt((nsteps - 1.5) * dt)]
    else:
        args += ["U=0", "rest_max_time=" + fmt((nsteps - 0.5) * dt), "shear_time=0"]
    return args


def check_case(case, dt):
    L = case["box"]
    for d in case["discs"]:
        assert d["r"] < d["x"] < L - d["r"] or case["walls"] != "none", "disc on a wall"
        assert 0 <= d["x"] < L and 0 < d["y"] < L, "disc outside the box"
        if case["walls"] == "belt":
            y1 = d["y"] + d["vy"] * dt
            if not (y1 - d["r"] > 0 and L - y1 > d["r"]):
                raise SystemExit("case: a disc touches a belt wall at step 1 (demsim's belts "
                                 "start at step 2)")


# ---- Output readers -------------------------------------------------------------------
def read_demsim(path):
    """{step: [(x, y, vx, vy, omega), ...] by id}"""
    out = {}
    with open(path) as fp:
        for row in csv.DictReader(fp):
            s = int(row["step"])
            out.setdefault(s, []).append((int(row["id"]), float(row["x"]), float(row["y"]),
                                          float(row["vx"]), float(row["vy"]), float(row["omega"])))
    return {s: [t[1:] for t in sorted(v)] for s, v in out.items()}


def read_lammps_dump(path):
    """{step: [(x, y, vx, vy, omega, fx, fy, tz, m), ...] by id}"""
    out = {}
    with open(path) as fp:
        lines = fp.read().split("\n")
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            step = int(lines[i + 1])
            n = int(lines[i + 3])
            cols = lines[i + 8].split()[2:]
            rows = []
            for line in lines[i + 9:i + 9 + n]:
                vals = dict(zip(cols, line.split()))
                rows.append((int(vals["id"]),) + tuple(float(vals[c]) for c in
                            ("x", "y", "vx", "vy", "omegaz", "fx", "fy", "tqz", "mass")))
            out[step] = [t[1:] for t in sorted(rows)]
            i += 9 + n
        else:
            i += 1
    return out


def half_step(lam, discs, dt):
    """LAMMPS's v(n) -> v(n - 1/2) = v(n) - dt/2 f(n)/m, same for omega with I = m r^2/2."""
    out = {}
    for s, rows in lam.items():
        out[s] = []
        for (x, y, vx, vy, w, fx, fy, tz, _), d in zip(rows, discs):
            m = d["m"]
            inertia = 0.5 * m * d["r"] ** 2
            out[s].append((x, y, vx - dt / 2 * fx / m, vy - dt / 2 * fy / m, w - dt / 2 * tz / inertia))
    return out


def compare(a, b, steps, period=None):
    """Worst |dx|, |dv|, |domega| (value, step) between two {step: [(x, y, vx, vy, w)]};
    velocities from step 1 on (step 0: demsim holds v(1/2), LAMMPS v(0)). With a
    period, x differences are taken modulo it (LAMMPS wraps x only when it
    re-neighbours, demsim at every step)."""
    worst = dict(x=(0.0, 0), v=(0.0, 0), w=(0.0, 0))
    for s in steps:
        for (xa, ya, vxa, vya, wa), (xb, yb, vxb, vyb, wb) in zip(a[s], b[s]):
            ddx = xa - xb
            if period:
                ddx -= period * round(ddx / period)
            cand = dict(x=math.hypot(ddx, ya - yb))
            if s > 0:
                cand.update(v=math.hypot(vxa - vxb, vya - vyb), w=abs(wa - wb))
            for key, val in cand.items():
                if not val <= worst[key][0]:  # NaN counts as worst
                    worst[key] = (val, s)
    return worst


def read_series(path):
    with open(path) as fp:
        return list(csv.DictReader(fp))


# ---- Running --------------------------------------------------------------------------
def run(cmd, cwd, what):
    p = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        sys.stderr.write("%s failed (exit %d): %s\n%s" % (what, p.returncode, " ".join(cmd), p.stderr[-2000:]))
        raise SystemExit(2)
    return p.stdout


def run_case(name, scale, demsim, lmp, workroot, with_ref=False):
    case = CASES[name]
    dt = 1e-3 / scale
    nsteps = int(round(case["steps"] * scale))
    every = int(round(case["every"] * scale))
    check_case(case, dt)
    work = os.path.join(workroot, "%s_s%g" % (name, scale))
    init = write_inputs(case, name, work, dt, nsteps, every)
    series_text = run([demsim] + demsim_args(case, dt, nsteps, every, init), work, "demsim")
    with open(os.path.join(work, "dem_series.csv"), "w") as fp:
        fp.write(series_text)
    run([lmp, "-in", "in.lmp", "-log", "lmp.log", "-screen", "none", "-nocite"], work, "lmp")
    dem = read_demsim(os.path.join(work, "dem_discs.csv"))
    lam_raw = read_lammps_dump(os.path.join(work, "lmp.dump"))
    series = read_series(os.path.join(work, "dem_series.csv"))
    discs = case["discs"]
    n = len(discs)
    steps = sorted(set(dem) & set(lam_raw))
    if case.get("expect") == "differ":
        return crossing_result(name, case, scale, dt, nsteps, dem, lam_raw, steps)
    if not steps or steps[-1] != nsteps or steps[0] != 0 or len(steps) != len(dem):
        raise SystemExit("%s: step sets do not line up (demsim %s..%s, lammps %s..%s)" %
                         (name, min(dem), max(dem), min(lam_raw), max(lam_raw)))
    if any(len(lam_raw[s]) != n for s in steps):
        raise SystemExit("%s: LAMMPS lost discs" % name)
    for k, d in enumerate(discs):
        if lam_raw[0][k][8] != d["m"]:
            raise SystemExit("%s: LAMMPS mass of disc %d is %r, not %r" % (name, k, lam_raw[0][k][8], d["m"]))
    lam = half_step(lam_raw, discs, dt)
    period = case["box"] if case.get("periodic") else None
    worst = compare(dem, lam, steps, period)
    raw = compare(dem, {s: [t[:5] for t in lam_raw[s]] for s in steps}, steps, period)
    worst["vraw"], worst["wraw"] = raw["v"], raw["w"]
    vscale = max(math.hypot(t[2], t[3]) for s in steps for t in dem[s])
    wscale = max(abs(t[4]) for s in steps for t in dem[s])
    refs = {}
    if with_ref and case.get("law", "linear") == "linear":
        for mode in ("rotate", "project"):
            out = os.path.join(work, "ref_%s.csv" % mode)
            run([sys.executable, os.path.join(HERE, "ref.py"), "--history", mode, init, fmt(case["box"]),
                 fmt(dt), str(nsteps), str(every),
                 case["walls"] + ("+periodic" if case.get("periodic") else ""), fmt(case.get("U", 0.0)),
                 fmt(case["cn"]), fmt(case["cs"]), fmt(case["ck"]), fmt(case["cv"]), out], work, "ref.py")
            refs[mode] = read_demsim(out)
        refs = dict(dem_rotate=compare(dem, refs["rotate"], steps, period),
                    lmp_project=compare(lam, refs["project"], steps, period),
                    dem_project=compare(dem, refs["project"], steps, period),
                    lmp_rotate=compare(lam, refs["rotate"], steps, period))
    rows = series[1:]
    contact_steps = sum(1 for r in rows if int(r["n_contacts"]) + int(r["n_wall_contacts"]) > 0)
    sliding_steps = sum(1 for r in rows if int(r["n_sliding"]) > 0)
    wall_steps = sum(1 for r in rows if int(r["n_wall_contacts"]) > 0)
    wraps = 0
    if case.get("periodic"):
        wraps = sum(1 for s in steps[1:] for k in range(n)
                    if abs(dem[s][k][0] - dem[steps[steps.index(s) - 1]][k][0]) > case["box"] / 2)
    if case["walls"] == "none" and wall_steps:
        raise SystemExit("%s: a disc touched a demsim wall (the LAMMPS run has none)" % name)
    tol = case["tol"]
    ok = all(worst[k][0] <= tol[k] for k in ("x", "v", "w"))
    # each program against the reference with its own history rule: round-off only
    ok_ref = all(refs[p][k][0] <= REF_TOL[k] for p in ("dem_rotate", "lmp_project") if p in refs
                 for k in ("x", "v", "w"))
    ok = ok and ok_ref
    return dict(name=name, scale=scale, dt=dt, nsteps=nsteps, n=n, worst=worst, ok=ok, refs=refs,
                tol=tol, vscale=vscale, wscale=wscale, rows=len(rows),
                contact_rows=contact_steps, sliding_rows=sliding_steps, wall_rows=wall_steps,
                wraps=wraps)


def crossing_result(name, case, scale, dt, nsteps, dem, lam, steps):
    """e_wall_crossing: where each program's disc went (one disc)."""
    r = case["discs"][0]["r"]
    dem_min_x = min(dem[s][0][0] for s in steps)
    lam_last = max(s for s in lam if lam[s])
    lam_min_x = min(lam[s][0][0] for s in lam if lam[s])
    lost = len(lam[steps[-1]]) == 0
    xd_end = dem[steps[-1]][0][0]
    text = ("%-27s dt=%-7g steps=%-5d demsim: min x %.3f (overlap %.3f > r = %g), x at end %.3f, "
            "vx at end %+.1f; LAMMPS: min x %.3f, %s" %
            (name, dt, nsteps, dem_min_x, r - dem_min_x, r, xd_end, dem[steps[-1]][0][2], lam_min_x,
             "disc lost through the wall (last seen at step %d)" % lam_last if lost else
             "x at end %.3f" % lam[steps[-1]][0][0]))
    differs = lost or abs(lam[steps[-1]][0][0] - xd_end) > 0.1
    return dict(name=name, text=text, ok=differs and xd_end > r, expect="differ")


def report(res):
    if res.get("expect") == "differ":
        print(res["text"] + ("  (differs as expected)" if res["ok"] else "  UNEXPECTED"))
        sys.stdout.flush()
        return
    w = res["worst"]
    print("%-27s dt=%-7g steps=%-5d discs=%-2d |dx|=%.2e (step %d) |dv|=%.2e |dw|=%.2e  "
          "raw |dv|=%.2e |dw|=%.2e  [max |v|=%.3g |w|=%.3g; rows with contact %d, wall contact %d, sliding %d of %d%s]  %s"
          % (res["name"], res["dt"], res["nsteps"], res["n"], w["x"][0], w["x"][1], w["v"][0], w["w"][0],
             w["vraw"][0], w["wraw"][0], res["vscale"], res["wscale"], res["contact_rows"],
             res["wall_rows"], res["sliding_rows"], res["rows"],
             "; %d periodic wraps" % res["wraps"] if res["wraps"] else "",
             "ok" if res["ok"] else "FAIL (tol x %.0e v %.0e w %.0e)" % (res["tol"]["x"], res["tol"]["v"], res["tol"]["w"])))
    for key, label in (("dem_rotate", "demsim  vs ref(rotate) "), ("lmp_project", "LAMMPS  vs ref(project)"),
                       ("dem_project", "demsim  vs ref(project)"), ("lmp_rotate", "LAMMPS  vs ref(rotate) ")):
        if key in res["refs"]:
            r = res["refs"][key]
            own = key in ("dem_rotate", "lmp_project")
            bad = own and any(r[k][0] > REF_TOL[k] for k in ("x", "v", "w"))
            print("    %s |dx|=%.2e |dv|=%.2e |dw|=%.2e%s" % (label, r["x"][0], r["v"][0], r["w"][0],
                  (" FAIL (round-off expected: tol %.0e %.0e %.0e)" % (REF_TOL["x"], REF_TOL["v"], REF_TOL["w"]))
                  if bad else (" (own rule: round-off)" if own else "")))
    sys.stdout.flush()


def convergence(name, a):
    """Differences at dt, dt/10 and dt/100 (same physical time and output times). The
    kernel and LAMMPS differ only by an O(dt) term (the history transport, README.md),
    so from dt/10 to dt/100 the worst |dv| and |domega| must shrink by about 10
    (accepted: 5..20). The dt -> dt/10 ratio is printed too: in the many-disc cases
    dt = 1e-3 is not yet asymptotic (its trajectory itself differs by O(dt) from the
    finer ones, and collisions amplify differences differently). The raw full-step
    vs half-step velocity difference is O(dt) by construction."""
    res = [run_case(name, s, a.demsim, a.lmp, a.work) for s in (1.0, 10.0, 100.0)]
    for r in res:
        report(r)
    ok = True
    parts = []
    for k, label in (("x", "|dx|"), ("v", "|dv|"), ("w", "|dw|"), ("vraw", "raw |dv|"), ("wraw", "raw |dw|")):
        d = [r["worst"][k][0] for r in res]
        ratios = [d[i] / d[i + 1] if d[i + 1] > 0 else float("inf") for i in (0, 1)]
        parts.append("%s %.2e -> %.2e -> %.2e (x%.1f, x%.1f)" % (label, d[0], d[1], d[2], ratios[0], ratios[1]))
        if k in ("v", "w") and not 5.0 <= ratios[1] <= 20.0:
            ok = False
    print("  convergence %s: dt 1e-3 -> 1e-4 -> 1e-5:\n    %s\n    %s" %
          (name, "\n    ".join(parts), "ok (linear in dt)" if ok else "FAIL"))
    sys.stdout.flush()
    return ok


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cases", nargs="*")
    ap.add_argument("--list", action="store_true")
    ap.add_argument("--demsim", default=os.path.join(ROOT, "build", "demsim"))
    ap.add_argument("--lmp", default="lmp")
    ap.add_argument("--work", default=os.path.join(ROOT, "build", "lammps_compare"))
    ap.add_argument("--scale", type=float, action="append",
                    help="dt divisor (repeatable; default 1)")
    ap.add_argument("--no-tol", action="store_true", help="report only, exit 0")
    ap.add_argument("--convergence", action="store_true",
                    help="run each case at dt and dt/10 and check that the differences shrink ~10x")
    ap.add_argument("--ref", action="store_true",
                    help="also run ref.py with both history rules and compare (slow)")
    ap.add_argument("--naive-start", action="store_true",
                    help="give LAMMPS demsim's initial velocities unchanged (shows the start-up offset)")
    a = ap.parse_args()
    global NAIVE_START
    NAIVE_START = a.naive_start
    if a.list:
        for k, c in CASES.items():
            print("%-27s %s" % (k, c["desc"]))
        return 0
    names = a.cases or list(CASES)
    for nm in names:
        if nm not in CASES:
            sys.stderr.write("unknown case %s (--list)\n" % nm)
            return 2
    bad = 0
    if a.convergence:
        for nm in names:
            bad += not convergence(nm, a)
        return 0 if (bad == 0 or a.no_tol) else 1
    for nm in names:
        for s in a.scale or [1.0]:
            res = run_case(nm, s, a.demsim, a.lmp, a.work, a.ref)
            report(res)
            bad += not res["ok"]
    return 0 if (bad == 0 or a.no_tol) else 1


if __name__ == "__main__":
    sys.exit(main())
