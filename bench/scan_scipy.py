#!/usr/bin/python3
"""Phase-scan benchmark: `stsp scan` against SciPy doing the same per-point work.

Part 1, the same work on both sides: one grid line (w0 = 190, z0 = 450..700,
40 points, U_max = 1) in continuation mode: a transient to the C1 rotating
wave at the first point, then at every point Newton shooting of the periodic
orbit from the neighbour's (variational equations for the monodromy, DOP853
at rtol 1e-8) and the Floquet multipliers. Ratio of CPU times.

Part 2: the 100 x 100 (w0 150..300, z0 0..800) phase diagram with 1 and 2
threads (wall and CPU time), and a check that both tables are identical.

usage: bench/scan_scipy.py [BUILD_DIR] [--skip-grid]
"""
import os
import sys
import tempfile

import bench_common as bc  # first: it selects Debian's Python
import numpy as np
from scipy.integrate import solve_ivp

from c1_scipy import N, rhs_jac


def flow(x0, T, w0, z0):
    n = 3 * N

    def var(t, z):
        f, J = rhs_jac(z[:n], w0, z0)
        return np.concatenate([f, (J @ z[n:].reshape(n, n)).ravel()])

    z = np.concatenate([x0, np.eye(n).ravel()])
    sol = solve_ivp(var, (0, T), z, method="DOP853", rtol=1e-8, atol=1e-10)
    return sol.y[:n, -1], sol.y[n:, -1].reshape(n, n)


def shoot(x0, T, w0, z0, tol=1e-7, max_it=15):
    """Newton on (phi(x0, T) - x0, nu.(x0 - anchor)) with the anchor at x0."""
    n = 3 * N
    anchor = x0.copy()
    nu = rhs_jac(anchor, w0, z0)[0]
    nu /= np.linalg.norm(nu)
    for _ in range(max_it):
        xe, M = flow(x0, T, w0, z0)
        r = np.concatenate([xe - x0, [nu @ (x0 - anchor)]])
        if np.linalg.norm(r) <= tol * (1 + np.abs(x0).max()):
            return x0, T, M, True
        Jz = np.zeros((n + 1, n + 1))
        Jz[:n, :n] = M - np.eye(n)
        Jz[:n, n] = rhs_jac(xe, w0, z0)[0]
        Jz[n, :n] = nu
        dz = np.linalg.solve(Jz, -r)
        x0, T = x0 + dz[:n], T + dz[n]
    return x0, T, M, False


def transient(w0, z0):
    s0 = np.array([0, 0, 0, 1, 1, 1, 0.2, 0.55, 0.9])
    f = lambda t, s: rhs_jac(s, w0, z0)[0]
    s = solve_ivp(f, (0, 60), s0, method="DOP853", rtol=1e-9, atol=1e-11).y[:, -1]
    # Upward crossings of x1 through its mean give the period guess.
    sol = solve_ivp(f, (0, 30), s, method="DOP853", rtol=1e-9, atol=1e-11, dense_output=True)
    t = np.linspace(0, 30, 30001)
    x1 = sol.sol(t)[0]
    mid = 0.5 * (x1.max() + x1.min())
    up = t[1:][(x1[:-1] < mid) & (x1[1:] >= mid)]
    return sol.sol(up[-1]), float(np.mean(np.diff(up[-4:])))


def scipy_line(z0s, w0=190.0):
    x, T = transient(w0, z0s[0])
    rows = []
    for z0 in z0s:
        x, T, M, ok = shoot(x, T, w0, z0)
        mu = np.linalg.eigvals(M)
        rows.append((z0, T, ok, sorted(abs(mu))[-2]))
    return rows


def measure(build, grid=True, quick=False):
    grid = grid and not quick
    stsp = build / "tools" / "stsp"
    z0s = np.linspace(450, 700, 40)
    rows, checks = [], []
    with tempfile.TemporaryDirectory(prefix="stsp-bench-") as tmp:
        line = os.path.join(tmp, "line.csv")
        best = (float("inf"), float("inf"))
        for _ in range(1 if quick else 3):
            if os.path.exists(line):
                os.remove(line)
            wall, cpu = bc.run_timed([stsp, "scan", "--w0", "190", "--z0", "450:700:40",
                                      "--threads", "1", "--progress", "never", "-o", line])
            best = (min(best[0], wall), min(best[1], cpu))
        scipy_rows, s_wall, s_cpu = bc.timed(lambda: scipy_line(z0s))
        with open(line) as f:
            lines = [l for l in f.read().splitlines() if l and not l.startswith("#")][1:]
        Tc = [float(l.split(",")[5]) for l in lines]
        dT = max(abs(r[1] - t) for r, t in zip(scipy_rows, Tc))
        rows.append({"work": "line of 40 orbits + Floquet (w0 = 190, z0 = 450..700)",
                     "toolkit": "`stsp scan`, 1 thread", "wall_s": best[0], "cpu_s": best[1],
                     "baseline": "SciPy DOP853 + Newton", "baseline_cpu_s": s_cpu,
                     "baseline_wall_s": s_wall, "ratio": s_cpu / best[1]})
        checks.append(f"periods of the line agree to {dT:.1e} s; SciPy converged at "
                      f"{sum(r[2] for r in scipy_rows)} of 40 points")
        if grid:
            tables = []
            for threads in (1, 2):
                out = os.path.join(tmp, f"grid_{threads}.csv")
                wall, cpu = bc.run_timed([stsp, "scan", "--w0", "150:300:100", "--z0",
                                          "0:800:100", "--threads", str(threads), "--progress",
                                          "never", "-o", out])
                with open(out) as f:
                    tables.append(f.read())
                rows.append({"work": "100 x 100 phase diagram (w0 150..300, z0 0..800)",
                             "toolkit": f"`stsp scan`, {threads} thread{'s' if threads > 1 else ''}",
                             "wall_s": wall, "cpu_s": cpu, "baseline": None,
                             "baseline_cpu_s": None, "baseline_wall_s": None, "ratio": None})
            kinds = {}
            for l in [l for l in tables[0].splitlines() if l and not l.startswith("#")][1:]:
                k = l.split(",")[3]
                kinds[k] = kinds.get(k, 0) + 1
            checks.append("the 1- and 2-thread tables are "
                          + ("identical" if tables[0] == tables[1] else "DIFFERENT")
                          + "; points: " + ", ".join(f"{v} {k}" for k, v in sorted(kinds.items())))
    return {"rows": rows, "line_period_difference_s": dT, "checks": checks}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    r = measure(bc.build_dir(args[0] if args else None), grid="--skip-grid" not in sys.argv)
    for row in r["rows"]:
        base = (f"; {row['baseline']} {row['baseline_cpu_s']:.2f} s CPU, "
                f"ratio {row['ratio']:.1f}x" if row["ratio"] else "")
        print(f"{row['work']}: {row['toolkit']} {row['wall_s']:.2f} s wall, "
              f"{row['cpu_s']:.2f} s CPU{base}")
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
