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

build = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "build")

# C1 from data/presets.csv with the constants of MODEL.md.
N, GAMMA, A, W0, Z0, UMAX, TU, TPHI = 3, 20.0, 0.4, 190.0, 600.0, 1.0, 0.3, 0.6


def rhs(t, s):
    x, u, phi = s[:N], s[N:2 * N], s[2 * N:]
    y = 1.0 / (1.0 + np.exp(-A * x))
    e = u * phi * y
    dx = -GAMMA * x + W0 * y - Z0 * (e.sum() - e)
    du = (1.0 + (UMAX - 1.0) * y - u) / TU
    dphi = (1.0 - u * y / UMAX - phi) / TPHI
    return np.concatenate([dx, du, dphi])


def jac(t, s):
    x, u, phi = s[:N], s[N:2 * N], s[2 * N:]
    y = 1.0 / (1.0 + np.exp(-A * x))
    dy = A * y * (1 - y)
    J = np.zeros((3 * N, 3 * N))
    for j in range(N):
        for i in range(N):
            if i != j:
                J[i, j] = -Z0 * u[j] * phi[j] * dy[j]
                J[i, N + j] = -Z0 * phi[j] * y[j]
                J[i, 2 * N + j] = -Z0 * u[j] * y[j]
        J[j, j] = -GAMMA + W0 * dy[j]
        J[N + j, j] = (UMAX - 1) * dy[j] / TU
        J[N + j, N + j] = -1 / TU
        J[2 * N + j, j] = -u[j] * dy[j] / (UMAX * TPHI)
        J[2 * N + j, N + j] = -y[j] / (UMAX * TPHI)
        J[2 * N + j, 2 * N + j] = -1 / TPHI
    return J


# The toolkit's default start (include/stsp/stsp_network.hpp).
x0 = np.concatenate([np.zeros(N), np.ones(N), 0.2 + 0.7 * np.arange(N) / (N - 1)])

reps = 3
best = np.inf
for _ in range(reps):
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, 100.0), x0, method="LSODA", jac=jac, rtol=1e-10, atol=1e-10)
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
