"""fig7.py - the paper's Fig 7 from Python: the friction dissipation rate of the slowly
sheared array (exp=paper-u0.05: U = 0.05, the rate_capped reading of eq 9), long quiet
stretches and sudden slips. Runs the experiment through the C ABI (demkernel) and plots
with matplotlib.

    PYTHONPATH=python /usr/bin/python3 python/examples/fig7.py [--shear-time 200] [--out fig7.png]
"""
import argparse

import demkernel as dk


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--shear-time", type=float, default=200.0)
    ap.add_argument("--every", type=int, default=20, help="steps between samples (0.02 s)")
    ap.add_argument("--out", default="fig7.png")
    a = ap.parse_args()

    w = dk.experiment("paper-u0.05", shear_time=a.shear_time)
    dt = w.params()["dt"]
    while w.phase != "shear":
        w.step(1)
    start = w.step_count
    t, rate = [], []
    L = w.ledger()
    prev = L["d_friction_dd"] + L["d_friction_dw"]
    end = start + int(round(a.shear_time / dt))
    while w.step_count < end:
        w.step(min(a.every, end - w.step_count))
        L = w.ledger()
        now = L["d_friction_dd"] + L["d_friction_dw"]
        t.append((w.step_count - start) * dt)
        rate.append((now - prev) / (a.every * dt))
        prev = now

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.2))
    ax.plot(t, rate, lw=0.6, color="k")
    ax.set_xlabel("shear time t (s)")
    ax.set_ylabel("friction dissipation rate")
    ax.set_title("U = 0.05 (paper-u0.05): quiet stretches and slips")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print("fig7.py: %d samples over %.0f s of shear -> %s" % (len(t), a.shear_time, a.out))


if __name__ == "__main__":
    main()
