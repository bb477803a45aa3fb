#!/usr/bin/python3
"""Phase-scan benchmark: `stsp scan` against SciPy doing the same per-point work.

Part 1, same work in both: one grid line (w0 = 190, z0 = 450..700, 40 points,
U_max = 1) in continuation mode: a transient to the C1 rotating wave at the
first point, then at every point Newton shooting of the periodic orbit from
the neighbour's (variational equations for the monodromy, DOP853 at rtol 1e-8)
and the Floquet multipliers. Prints both times and their ratio.

Part 2: the 100 x 100 (w0 150..300, z0 0..800) scan of the issue with 1 and 2
threads (wall and CPU time; the machine may be shared, so CPU time is quoted
too).

Usage: bench/scan_scipy.py BUILD_DIR [--skip-grid]
"""
import os
import subprocess
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

from c1_scipy import N, rhs_jac  # bench/ is on sys.path when run as a script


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


def run(cmd):
    t0 = time.perf_counter()
    r0 = os.times()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    r1 = os.times()
    return time.perf_counter() - t0, (r1.children_user - r0.children_user) + (
        r1.children_system - r0.children_system)


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    stsp = os.path.join(build, "tools", "stsp")
    z0s = np.linspace(450, 700, 40)
    out = "/tmp/stsp_bench_line.csv"
    if os.path.exists(out):
        os.remove(out)
    wall_c, cpu_c = run([stsp, "scan", "--w0", "190", "--z0", "450:700:40", "--threads", "1",
                         "--progress", "never", "-o", out])
    t0 = time.perf_counter()
    rows = scipy_line(z0s)
    wall_s = time.perf_counter() - t0
    print(f"line of 40 orbits (shooting + Floquet): stsp {wall_c:.2f} s wall ({cpu_c:.2f} s CPU), "
          f"SciPy {wall_s:.2f} s; SciPy / stsp = {wall_s / wall_c:.1f} (wall)")
    with open(out) as f:
        lines = f.read().splitlines()[2:]
    Tc = [float(l.split(",")[5]) for l in lines]
    print("  period agreement max |T_scipy - T_stsp| =",
          f"{max(abs(r[1] - t) for r, t in zip(rows, Tc)):.2e} s;",
          "scipy converged at", sum(r[2] for r in rows), "of 40 points")
    if "--skip-grid" in sys.argv:
        return
    for threads in (1, 2):
        out = f"/tmp/stsp_bench_grid_{threads}.csv"
        if os.path.exists(out):
            os.remove(out)
        wall, cpu = run([stsp, "scan", "--w0", "150:300:100", "--z0", "0:800:100", "--threads",
                         str(threads), "--progress", "never", "-o", out])
        print(f"100 x 100 scan, {threads} thread(s): {wall:.1f} s wall, {cpu:.1f} s CPU")
    same = open("/tmp/stsp_bench_grid_1.csv").read() == open("/tmp/stsp_bench_grid_2.csv").read()
    print("  1- and 2-thread tables identical:", same)


if __name__ == "__main__":
    main()
