#!/usr/bin/python3
"""Issue 3 baseline: the C1 limit cycle and its Floquet multipliers at rtol
1e-10 in SciPy, from the preset's default start, transient included:
solve_ivp (RK45 with a Poincare-section event) for the transient and return
time, scipy.optimize.root (hybr) on the single-shooting residual with its
Jacobian from the variational equations (solve_ivp DOP853, rtol 1e-10), and
numpy's eigenvalues of the monodromy. Runs the toolkit's bench_orbit in the
same script, prints the time ratios and checks both give the same orbit.

usage: /usr/bin/python3 bench/orbit_scipy.py [BUILD_DIR]
"""
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import root

from c1_scipy import N, default_start, jac, rhs  # bench/ is on sys.path when run as a script

build = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "build")


n = 3 * N


def variational(t, z):
    s = z[:n]
    S = z[n:].reshape(n, n)
    return np.concatenate([rhs(t, s), (jac(s) @ S).ravel()])


def flow(x0, T, with_jac):
    if not with_jac:
        sol = solve_ivp(rhs, (0, T), x0, method="DOP853", rtol=1e-10, atol=1e-12)
        return sol.y[:, -1], None
    z0 = np.concatenate([x0, np.eye(n).ravel()])
    sol = solve_ivp(variational, (0, T), z0, method="DOP853", rtol=1e-10, atol=1e-12)
    z = sol.y[:, -1]
    return z[:n], z[n:].reshape(n, n)


def orbit():
    x0 = default_start()
    # Transient, then the section x1 = middle of its range, crossed upwards.
    pre = solve_ivp(rhs, (0, 10), x0, method="RK45", rtol=1e-9, atol=1e-11, dense_output=True)
    ts = np.linspace(5, 10, 2000)
    x1 = pre.sol(ts)[0]
    level = 0.5 * (x1.min() + x1.max())
    ev = lambda t, s: s[0] - level
    ev.direction = 1
    sol = solve_ivp(rhs, (10, 200), pre.y[:, -1], method="RK45", rtol=1e-9, atol=1e-11,
                    events=ev)
    te, ye = sol.t_events[0], sol.y_events[0]
    k = next(i for i in range(1, len(te))
             if np.max(np.abs(ye[i] - ye[i - 1]) / (1 + np.abs(ye[i]))) < 1e-6)
    xg, Tg = ye[k], te[k] - te[k - 1]
    f0 = rhs(0, xg)
    normal = f0 / np.linalg.norm(f0)
    cache = {}

    def resid(z):
        end, M = flow(z[:n], z[n], True)
        cache["M"] = M
        r = np.concatenate([end - z[:n], [normal @ (z[:n] - xg)]])
        Jr = np.zeros((n + 1, n + 1))
        Jr[:n, :n] = M - np.eye(n)
        Jr[:n, n] = rhs(0, end)
        Jr[n, :n] = normal
        return r, Jr

    res = root(resid, np.concatenate([xg, [Tg]]), jac=True, method="hybr", options={"xtol": 1e-12})
    assert res.success, res.message
    mu = np.linalg.eigvals(cache["M"])
    return res.x[n], mu[np.argsort(-np.abs(mu))]


reps = 3
best = np.inf
for _ in range(reps):
    t0 = time.perf_counter()
    T_scipy, mu_scipy = orbit()
    best = min(best, time.perf_counter() - t0)
scipy_ms = best * 1e3

out = subprocess.run([str(build / "bench" / "bench_orbit"), "--benchmark_format=json",
                      "--benchmark_filter=BM_(OrbitFloquetC1|TransientC1|MonodromyC1)"],
                     check=True, capture_output=True, text=True).stdout
res = {b["name"]: b for b in json.loads(out)["benchmarks"]}

csv = subprocess.run([str(build / "tools" / "stsp"), "orbit", "--preset", "C1", "--multipliers",
                      "--format", "csv", "--precision", "15"],
                     check=True, capture_output=True, text=True).stdout.strip().splitlines()
row = dict(zip(csv[0].split(","), csv[1].split(",")))
T_ours = float(row["period_s"])
mu_ours = np.array([float(row[f"mu{k}_abs"]) for k in range(1, n + 1)])

print(f"SciPy (RK45 transient, root hybr + DOP853 variational equations), C1, rtol 1e-10: "
      f"{scipy_ms:9.2f} ms")
for name, b in res.items():
    ms = b["real_time"] if b["time_unit"] == "ms" else b["real_time"] / 1e6
    extra = "" if not name.startswith("BM_OrbitFloquetC1") else \
        f"   SciPy/toolkit = {scipy_ms / ms:7.1f}x   |mu_trivial - 1| = {b['mu_trivial_err']:.1e}"
    print(f"{name:32s} {ms:9.3f} ms{extra}")
print(f"period: toolkit {T_ours:.12f}  SciPy {T_scipy:.12f}  "
      f"relative difference {abs(T_ours - T_scipy) / T_scipy:.1e}")
print("|mu| toolkit:", " ".join(f"{v:.3e}" for v in mu_ours[:3]),
      "  SciPy:", " ".join(f"{v:.3e}" for v in np.abs(mu_scipy[:3])))
