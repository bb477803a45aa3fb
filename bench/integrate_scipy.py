#!/usr/bin/python3
"""Integration baseline: the 100 s integration of C1 at rtol = atol = 1e-10 in
SciPy (solve_ivp, LSODA, analytic Jacobian) next to the toolkit's
bench_integrate (CVODES BDF and Adams, Odeint Dopri5 and Rosenbrock4) in the
same run; ratios of CPU times, and a check that both reach the same state.

usage: bench/integrate_scipy.py [BUILD_DIR]
"""
import subprocess
import sys

import bench_common as bc  # first: it selects Debian's Python
import numpy as np
from scipy.integrate import solve_ivp

from c1_scipy import N, default_start, jac, rhs

METHODS = [("bdf", "CVODES BDF"), ("adams", "CVODES Adams"), ("dopri5", "Odeint Dopri5"),
           ("rosenbrock4", "Odeint Rosenbrock4")]


def measure(build, quick=False):
    reps = 1 if quick else 5
    x0 = default_start()
    sol, wall, cpu = bc.timed(lambda: solve_ivp(rhs, (0.0, 100.0), x0, method="LSODA",
                                                jac=lambda t, s: jac(s), rtol=1e-10,
                                                atol=1e-10), repetitions=reps)
    assert sol.success, sol.message
    res = bc.gbench(build, "bench_integrate", "BM_(IntegrateC1|Rhs)", repetitions=reps)
    csv = subprocess.run([str(build / "tools" / "stsp"), "simulate", "--preset", "C1", "--t-end",
                          "100", "--dt", "100", "--rtol", "1e-10", "--atol", "1e-10", "--format",
                          "csv"], check=True, capture_output=True, text=True).stdout
    ours = np.array([float(v) for v in csv.strip().splitlines()[-1].split(",")[1:1 + 3 * N]])
    dev = float(np.max(np.abs(ours - sol.y[:, -1])))
    rows = []
    for key, label in METHODS:
        b = res[f"BM_IntegrateC1_100s/{key}"]
        rows.append({"work": "C1, 100 s, rtol 1e-10", "toolkit": label, "cpu_s": b["cpu_s"],
                     "wall_s": b["wall_s"], "baseline": "SciPy LSODA", "baseline_cpu_s": cpu,
                     "baseline_wall_s": wall, "ratio": cpu / b["cpu_s"]})
    rj = res["BM_RhsAndJacobian"]
    return {"rows": rows, "rhs_jacobian_ns": rj["cpu_s"] * 1e9, "end_state_deviation": dev,
            "checks": [f"end states of SciPy and the toolkit agree to {dev:.1e}",
                       f"right-hand side + Jacobian of C1: {rj['cpu_s'] * 1e9:.0f} ns"]}


def main():
    r = measure(bc.build_dir(sys.argv[1] if len(sys.argv) > 1 else None))
    b = r["rows"][0]
    print(f"SciPy solve_ivp LSODA (analytic Jacobian), C1, 100 s, rtol 1e-10: "
          f"{b['baseline_cpu_s'] * 1e3:9.2f} ms CPU")
    for row in r["rows"]:
        print(f"{row['toolkit']:22s} {row['cpu_s'] * 1e3:9.2f} ms CPU   "
              f"SciPy / toolkit = {row['ratio']:7.1f}x")
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
