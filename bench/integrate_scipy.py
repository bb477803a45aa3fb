#!/usr/bin/python3
"""Issue 2 baseline: the 100 s integration of C1 at rtol 1e-10 in SciPy
(solve_ivp, LSODA, analytic Jacobian) next to the toolkit's benchmark, run in
the same script; prints the time ratios and checks both reach the same state.

usage: /usr/bin/python3 bench/integrate_scipy.py [BUILD_DIR]
"""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

from c1_scipy import N, default_start, jac, rhs  # bench/ is on sys.path when run as a script

build = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "build")


# The toolkit's default start (include/stsp/stsp_network.hpp).
x0 = default_start()

reps = 3
best = np.inf
for _ in range(reps):
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, 100.0), x0, method="LSODA", jac=lambda t, s: jac(s),
                    rtol=1e-10, atol=1e-10)
    best = min(best, time.perf_counter() - t0)
assert sol.success, sol.message
scipy_ms = best * 1e3

out = subprocess.run([str(build / "bench" / "bench_integrate"), "--benchmark_format=json",
                      "--benchmark_filter=BM_(IntegrateC1|Rhs)"],
                     check=True, capture_output=True, text=True).stdout
res = {b["name"]: b for b in json.loads(out)["benchmarks"]}

# Same end state (a chaos-free cycle, so trajectories stay close over 100 s).
simulate = subprocess.run([str(build / "tools" / "stsp"), "simulate", "--preset", "C1",
                           "--t-end", "100", "--dt", "100", "--rtol", "1e-10", "--atol", "1e-10",
                           "--format", "csv"], check=True, capture_output=True, text=True).stdout
ours = np.array([float(v) for v in simulate.strip().splitlines()[-1].split(",")[1:1 + 3 * N]])
dev = np.max(np.abs(ours - sol.y[:, -1]))

print(f"SciPy solve_ivp LSODA (analytic Jacobian), C1, 100 s, rtol 1e-10: {scipy_ms:9.2f} ms")
for name, b in res.items():
    if not name.startswith("BM_IntegrateC1"):
        continue
    ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
    print(f"{name:40s} {ms:9.2f} ms   SciPy/toolkit = {scipy_ms / ms:7.1f}x")
rj = res["BM_RhsAndJacobian"]
print(f"right-hand side + Jacobian (C1): {rj['real_time']:.1f} {rj['time_unit']}")
print(f"max |x_toolkit(100) - x_scipy(100)| = {dev:.2e}")
