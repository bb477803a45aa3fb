#!/usr/bin/python3
"""Cost against the number of neurons N (bench_network): `stsp simulate` with
CVODE BDF and the Krylov or the dense Newton solver, the three leading
Lyapunov exponents (RKF78, the default, and Dopri5), and the two dense pieces of an
orbit computation (the variational flow with the full 3N x 3N monodromy,
the Floquet multipliers of a formed monodromy), and whole orbits from their
transient guess, dense and matrix-free (per period of the orbit), and one
Newton iteration of shooting of either kind for any N. Each is
CPU time per simulated second (per call for the Floquet multipliers); the
exponent of N is fitted by least squares on log cost against log N over
N >= 30, where the fixed cost per step no longer dominates.

usage: bench/network_scaling.py [BUILD_DIR] [--plot PNG]
"""
import argparse
import math

import bench_common as bc  # first: it selects Debian's Python
import numpy as np

SERIES = [
    ("BM_NetworkSimulate/krylov", "simulate, BDF + Krylov (default from N = 8)", "per simulated s"),
    ("BM_NetworkSimulate/dense", "simulate, BDF + dense LU", "per simulated s"),
    ("BM_NetworkLyapunov/rkf78", "3 leading Lyapunov exponents (RKF78)", "per simulated s"),
    ("BM_NetworkLyapunov/dopri5", "3 leading Lyapunov exponents (Dopri5)", "per simulated s"),
    ("BM_NetworkMonodromy", "orbit: variational flow with the 3N x 3N monodromy",
     "per simulated s"),
    ("BM_NetworkFloquet", "orbit: Floquet multipliers of a formed monodromy", "per call"),
    ("BM_NetworkOrbit/dense",
     "orbit (N = 4, 10 rotating waves): dense shooting + all multipliers", "per period"),
    ("BM_NetworkOrbit/krylov",
     "orbit (N = 4, 10 rotating waves): matrix-free Newton-GMRES + 6 leading multipliers",
     "per period"),
    ("BM_NetworkNewtonStep/dense", "orbit: one dense Newton iteration (Ceres, full monodromy)",
     "per simulated s"),
    ("BM_NetworkNewtonStep/krylov", "orbit: one matrix-free Newton iteration (GMRES)",
     "per simulated s"),
    ("BM_NetworkLeadingMultipliers",
     "6 leading multipliers by Arnoldi (1 s flow map near a symmetric state)", "per simulated s"),
]
FIT_FROM = 30


def fit_exponent(ns, costs):
    pts = [(math.log(n), math.log(c)) for n, c in zip(ns, costs) if n >= FIT_FROM]
    if len(pts) < 2:
        return None
    x, y = np.array(pts).T
    return float(np.polyfit(x, y, 1)[0])


def measure(build, quick=False):
    sizes = "(3|4|10|30)" if quick else "[0-9]+"
    res = bc.gbench(build, "bench_network",
                    f"^BM_Network(Simulate/(krylov|dense)|Lyapunov/(rkf78|dopri5)|Monodromy|Floquet"
                    f"|Orbit/(dense|krylov)|NewtonStep/(dense|krylov)|LeadingMultipliers)/{sizes}$",
                    repetitions=1)
    series = []
    for prefix, label, unit in SERIES:
        pts = sorted((int(b["n"]), b["cpu_s"] / b.get("simulated_s", 1.0), b.get("steps"))
                     for name, b in res.items() if name.startswith(prefix + "/")
                     and name[len(prefix) + 1:].isdigit())
        ns = [p[0] for p in pts]
        costs = [p[1] for p in pts]
        series.append({"name": prefix, "label": label, "unit": unit, "n": ns, "cpu_s": costs,
                       "steps": [p[2] for p in pts], "exponent": fit_exponent(ns, costs)})
    by = {s["name"]: s for s in series}
    kr, de = by["BM_NetworkSimulate/krylov"], by["BM_NetworkSimulate/dense"]
    cheaper = [n for n, c in zip(de["n"], de["cpu_s"])
               if n in kr["n"] and kr["cpu_s"][kr["n"].index(n)] < c]
    rows = []
    for s in series:
        rows.append({"work": f"network of N neurons: {s['label']}",
                     "toolkit": f"N = {s['n'][0]}..{s['n'][-1]}",
                     "cpu_s": s["cpu_s"][-1], "wall_s": None, "baseline": None,
                     "baseline_cpu_s": None, "baseline_wall_s": None, "ratio": None,
                     "exponent": s["exponent"], "largest_n": s["n"][-1]})
    checks = [f"Krylov is cheaper than the dense LU from N = {min(cheaper)} on"
              if cheaper else "the dense LU was cheaper at every N measured"]
    return {"rows": rows, "series": series, "krylov_cheaper_from_n": min(cheaper) if cheaper else None,
            "checks": checks}


def plot(result, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5.6))
    for s, marker in zip(result["series"], "osD^v<>ph*"):
        exp = f" (slope {s['exponent']:.2f})" if s["exponent"] is not None else ""
        ax.loglog(s["n"], s["cpu_s"], marker=marker, label=s["label"] + exp)
    ns = np.array([3, 10000.0])
    ax.loglog(ns, 2e-4 * ns, "k:", lw=1, label="slope 1")
    ax.loglog(ns, 3e-6 * ns ** 3, "k--", lw=1, label="slope 3")
    ax.set_xlabel("neurons N")
    ax.set_ylabel("CPU seconds per simulated second (Floquet: per call; orbit: per period)")
    ax.set_ylim(5e-6, 1e2)
    ax.grid(True, which="major", alpha=0.3)
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2)
    ax.set_title("Cost against network size (bench/network_scaling.py)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?")
    ap.add_argument("--plot", help="write the figure to this PNG")
    args = ap.parse_args()
    r = measure(bc.build_dir(args.build))
    for s in r["series"]:
        exp = f"{s['exponent']:.2f}" if s["exponent"] is not None else "-"
        print(f"{s['label']} ({s['unit']}), fitted exponent {exp}")
        for n, c, st in zip(s["n"], s["cpu_s"], s["steps"]):
            print(f"  N = {n:6d}  {c * 1e3:10.2f} ms CPU" + (f"  {int(st)} steps" if st else ""))
    for c in r["checks"]:
        print(c)
    if args.plot:
        plot(r, args.plot)


if __name__ == "__main__":
    main()
