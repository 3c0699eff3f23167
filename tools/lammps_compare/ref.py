#!/usr/bin/env python3
"""ref.py - a plain-Python reference of the contact law, to attribute differences.

    ref.py --history rotate|project init.csv L dt nsteps every walls U cn cs ck cv out.csv

Central difference exactly as the kernel (v at half steps, a = 0 before the first
force pass), linear normal force, radius lever arm, half-plane walls, viscous force
-cv v (no viscous torque). The only switch is how a contact's tangential history is
carried from one step to the next while the contact normal turns:

  rotate   the kernel's rule: a scalar Fs along the current t, so |Fs| is kept
           (Fs* = Fs_old - cs dd);
  project  LAMMPS gran/hooke/history's rule: the shear displacement vector s is
           accumulated (s += v_rel,t dt) and then projected on the new tangent plane,
           s -= (s.n) n, which shortens it by cos(angle the normal turned in the step);
           F = -kt s, rescaled to xmu Fn when beyond it.

Writes step,t,id,x,y,theta,vx,vy,omega,r like demsim's discs= file (theta omitted: 0).
walls: none|fixed|belt|belt1 (belt: bottom +U, top -U from step 2 on, as demsim's protocol
with a rest step; belt1: from step 1 on, as demsim with rest_max_time=0 and LAMMPS);
"+periodic" appended: x periodic with period L, no left/right walls (minimum image).
"""
import csv
import math
import sys


def main(argv):
    if len(argv) != 15 or argv[1] != "--history" or argv[2] not in ("rotate", "project"):
        sys.stderr.write(__doc__)
        return 2
    mode = argv[2]
    init, L, dt, nsteps, every, walls, U, cn, cs, ck, cv, out = argv[3:]
    L, dt, U, cn, cs, ck, cv = map(float, (L, dt, U, cn, cs, ck, cv))
    nsteps, every = int(nsteps), int(every)
    periodic = walls.endswith("+periodic")
    walls = walls.replace("+periodic", "")
    with open(init) as fp:
        rows = list(csv.DictReader(fp))
    n = len(rows)
    x = [float(r["x"]) for r in rows]
    y = [float(r["y"]) for r in rows]
    rad = [float(r["r"]) for r in rows]
    m = [float(r["m"]) for r in rows]
    inertia = [float(r["I"]) for r in rows]
    vx = [float(r["vx"]) for r in rows]
    vy = [float(r["vy"]) for r in rows]
    w = [float(r["omega"]) for r in rows]
    ax = [0.0] * n
    ay = [0.0] * n
    al = [0.0] * n
    hist = {}  # (i, j) -> Fs (rotate) or (sx, sy) (project); j < 0: wall -1-k
    fp = open(out, "w")
    fp.write("step,t,id,x,y,theta,vx,vy,omega,r\n")

    def dump(step):
        for i in range(n):
            fp.write("%d,%r,%d,%r,%r,0,%r,%r,%r,%r\n" % (step, step * dt, i, x[i], y[i], vx[i], vy[i], w[i], rad[i]))

    def tangential(key, nx, ny, vt, fn):
        """Force on the first body along t = (-ny, nx)."""
        cap = ck * fn
        if mode == "rotate":
            trial = hist.get(key, 0.0) - cs * vt * dt
            fs = trial if abs(trial) <= cap else math.copysign(cap, trial)
            hist[key] = fs
            return fs
        sx, sy = hist.get(key, (0.0, 0.0))
        tx, ty = -ny, nx
        sx += vt * tx * dt
        sy += vt * ty * dt
        sn = sx * nx + sy * ny
        sx -= sn * nx
        sy -= sn * ny
        fx, fy = -cs * sx, -cs * sy
        f = math.hypot(fx, fy)
        if f > cap:
            sx *= cap / f
            sy *= cap / f
            fx *= cap / f
            fy *= cap / f
        hist[key] = (sx, sy)
        return fx * tx + fy * ty

    dump(0)
    for step in range(1, nsteps + 1):
        for i in range(n):
            vx[i] += ax[i] * dt
            vy[i] += ay[i] * dt
            w[i] += al[i] * dt
            x[i] += vx[i] * dt
            y[i] += vy[i] * dt
            if periodic:
                x[i] %= L
        fx = [0.0] * n
        fy = [0.0] * n
        tq = [0.0] * n
        touching = set()
        for i in range(n):
            for j in range(i + 1, n):
                dx, dy = x[j] - x[i], y[j] - y[i]
                if periodic:
                    dx -= L * round(dx / L)
                d = math.hypot(dx, dy)
                h = rad[i] + rad[j] - d
                if h <= 0:
                    continue
                nx, ny = dx / d, dy / d
                fn = cn * h
                vt = (vy[i] - vy[j]) * nx - (vx[i] - vx[j]) * ny + w[i] * rad[i] + w[j] * rad[j]
                fs = tangential((i, j), nx, ny, vt, fn)
                touching.add((i, j))
                gx, gy = fn * nx + fs * ny, fn * ny - fs * nx
                fx[i] -= gx
                fy[i] -= gy
                tq[i] += rad[i] * fs
                fx[j] += gx
                fy[j] += gy
                tq[j] += rad[j] * fs
        if walls != "none":
            ub = U if (walls == "belt" and step >= 2) or walls == "belt1" else 0.0
            for i in range(n):
                # (h, n, wall surface velocity) for left, right, bottom, top
                for k, (h, nx, ny, ux) in enumerate((
                        (rad[i] - x[i], -1.0, 0.0, 0.0), (rad[i] - (L - x[i]), 1.0, 0.0, 0.0),
                        (rad[i] - y[i], 0.0, -1.0, ub), (rad[i] - (L - y[i]), 0.0, 1.0, -ub))):
                    if h <= 0 or (periodic and k < 2):
                        continue
                    fn = cn * h
                    vt = vy[i] * nx - (vx[i] - ux) * ny + w[i] * rad[i]
                    fs = tangential((i, -1 - k), nx, ny, vt, fn)
                    touching.add((i, -1 - k))
                    fx[i] += -fn * nx - fs * ny
                    fy[i] += -fn * ny + fs * nx
                    tq[i] += rad[i] * fs
        for key in list(hist):
            if key not in touching:
                del hist[key]
        for i in range(n):
            ax[i] = (fx[i] - cv * vx[i]) / m[i]
            ay[i] = (fy[i] - cv * vy[i]) / m[i]
            al[i] = tq[i] / inertia[i]
        if step % every == 0 or step == nsteps:
            dump(step)
    fp.close()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
