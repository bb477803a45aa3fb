#!/usr/bin/python3
"""Periodic-orbit baseline: the C1 limit cycle and its Floquet multipliers at
rtol 1e-10 in SciPy, from the preset's default start, transient included:
solve_ivp (RK45 with a Poincare-section event) for the transient and return
time, scipy.optimize.root (hybr) on the single-shooting residual with its
Jacobian from the variational equations (solve_ivp DOP853, rtol 1e-10), and
numpy's eigenvalues of the monodromy. Runs the toolkit's bench_orbit in the
same script (the same work, and its parts), gives the ratios of CPU times
and checks both find the same orbit.

usage: bench/orbit_scipy.py [BUILD_DIR]
"""
import subprocess
import sys

import bench_common as bc  # first: it selects Debian's Python
import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import root

from c1_scipy import N, default_start, jac, rhs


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


PARTS = [("BM_OrbitFloquetC1/rkf78", "variational equations (RKF78, default)"),
         ("BM_OrbitFloquetC1/dopri5", "Dopri5 variational equations"),
         ("BM_OrbitFloquetC1/bdf", "CVODES sensitivities (BDF)"),
         ("BM_TransientC1", "of which: transient to the section (Dopri5)"),
         ("BM_MonodromyC1/rkf78", "of which: one period with the monodromy (RKF78)"),
         ("BM_MonodromyC1/dopri5", "one period with the monodromy, Dopri5"),
         ("BM_MonodromyC1/bdf", "one period with the monodromy, CVODES BDF"),
         ("BM_MonodromyC1/adams", "one period with the monodromy, CVODES Adams")]


def measure(build, quick=False):
    (T_scipy, mu_scipy), wall, cpu = bc.timed(orbit, repetitions=1 if quick else 3)
    res = bc.gbench(build, "bench_orbit", "BM_(OrbitFloquetC1|TransientC1|MonodromyC1)",
                    repetitions=1 if quick else 5)
    csv = subprocess.run([str(build / "tools" / "stsp"), "orbit", "--preset", "C1",
                          "--multipliers", "--format", "csv", "--precision", "15"],
                         check=True, capture_output=True, text=True).stdout.strip().splitlines()
    row = dict(zip(csv[0].split(","), csv[1].split(",")))
    T_ours = float(row["period_s"])
    mu_ours = np.array([float(row[f"mu{k}_abs"]) for k in range(1, n + 1)])
    rows = []
    for name, label in PARTS:
        b = res[name]
        full = name.startswith("BM_OrbitFloquetC1")
        rows.append({"work": "C1 cycle + Floquet, rtol 1e-10", "toolkit": label,
                     "cpu_s": b["cpu_s"], "wall_s": b["wall_s"],
                     "baseline": "SciPy" if full else None,
                     "baseline_cpu_s": cpu if full else None,
                     "baseline_wall_s": wall if full else None,
                     "ratio": cpu / b["cpu_s"] if full else None})
    rel = abs(T_ours - T_scipy) / T_scipy
    return {"rows": rows, "period_relative_difference": rel,
            "mu_trivial_err": res["BM_OrbitFloquetC1/rkf78"]["mu_trivial_err"],
            "checks": [f"periods of SciPy and the toolkit agree to {rel:.1e} (relative); "
                       "leading |mu|: toolkit " + " ".join(f"{v:.3e}" for v in mu_ours[:3])
                       + ", SciPy " + " ".join(f"{v:.3e}" for v in np.abs(mu_scipy[:3]))]}


def main():
    r = measure(bc.build_dir(sys.argv[1] if len(sys.argv) > 1 else None))
    print(f"SciPy (RK45 transient, root hybr + DOP853 variational equations), C1, rtol 1e-10: "
          f"{r['rows'][0]['baseline_cpu_s'] * 1e3:9.2f} ms CPU")
    for row in r["rows"]:
        extra = f"   SciPy / toolkit = {row['ratio']:7.1f}x" if row["ratio"] else ""
        print(f"{row['toolkit']:50s} {row['cpu_s'] * 1e3:9.3f} ms CPU{extra}")
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
