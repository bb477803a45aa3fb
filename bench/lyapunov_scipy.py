#!/usr/bin/python3
"""Lyapunov baseline: the full spectrum of C1 in SciPy, the computation of
`stsp lyapunov --preset C1` with its defaults (the QR method with the same
adaptive re-orthonormalisation rule, Dormand-Prince 5(4) via solve_ivp RK45
on the augmented system (x, q, V), rtol 1e-8, atol 1e-10, 100 s transient,
20 s alignment), next to the toolkit's bench_lyapunov in the same run.

SciPy needs about a minute for the 1000 s averaging of the default; so that
the whole benchmark stays short, both sides run the same job with a shorter
averaging time (--duration, 100 s by default) and the ratio of their CPU
times is the ratio per unit of work; the toolkit's full 1000 s run is timed
beside it. Prints both spectra.

usage: bench/lyapunov_scipy.py [BUILD_DIR] [--duration SECONDS]
"""
import argparse

import bench_common as bc  # first: it selects Debian's Python
import numpy as np
from scipy.integrate import solve_ivp

from c1_scipy import N, default_start, jac_parts, rate, rhs, rhs_parts, split

n = 3 * N
RTOL, ATOL = 1e-8, 1e-10
TRANSIENT, ALIGN, BLOCKS = 100.0, 20.0, 20
MAX_INTERVAL, LOG_TARGET = 1.0, np.log(1e3)
# The averaging times bench_lyapunov has a benchmark for.
TOOLKIT_DURATIONS = (100.0, 1000.0)


def augmented(t, z):
    x, u, phi = split(z[:n])
    y = rate(x)
    J = jac_parts(x, u, phi, y)
    V = z[n + 1:].reshape(n, n)
    return np.concatenate([rhs_parts(x, u, phi, y), [np.trace(J)], (J @ V).ravel()])


def spectrum(duration):
    x0 = default_start()
    x = solve_ivp(rhs, (0, TRANSIENT), x0, method="RK45", rtol=RTOL, atol=ATOL).y[:, -1]
    # The same seeded start is not needed: the spectrum does not depend on it.
    Q = np.linalg.qr(np.random.default_rng(1).standard_normal((n, n)))[0]
    t, h = TRANSIENT, 0.01
    t_avg0 = TRANSIENT + ALIGN
    t_end = t_avg0 + duration
    block_len = duration / BLOCKS
    bounds = [t_avg0] + [t_avg0 + (b + 1) * block_len for b in range(BLOCKS - 1)] + [t_end]
    block = -1
    sums = np.zeros((BLOCKS, n))
    div = 0.0
    intervals = 0
    while block < BLOCKS:
        boundary = bounds[block + 1]
        stop = min(t + h, boundary)
        if boundary - stop < 1e-6 * h:
            stop = boundary
        z0 = np.concatenate([x, [0.0], Q.ravel()])
        sol = solve_ivp(augmented, (t, stop), z0, method="RK45", rtol=RTOL, atol=ATOL)
        if not sol.success:
            raise RuntimeError(sol.message)
        z = sol.y[:, -1]
        V = z[n + 1:].reshape(n, n)
        q, R = np.linalg.qr(V)
        d = np.diag(R)
        q = q * np.sign(d)[None, :]
        logr = np.log(np.abs(d))
        lc = max(np.max(np.log(np.linalg.norm(V, axis=0)) - logr), 1e-3)
        length = stop - t
        if lc > 1.5 * LOG_TARGET and length > 1e-6:
            h = min(MAX_INTERVAL, length * max(0.25, LOG_TARGET / lc))
            continue
        if length >= 0.999 * h:
            h = min(MAX_INTERVAL, length * min(2.0, max(0.25, LOG_TARGET / lc)))
        if block >= 0:
            sums[block] += logr
            div += z[n]
            intervals += 1
        x, Q, t = z[:n], q, stop
        if stop == boundary:
            block += 1
    lam = sums.sum(axis=0) / duration
    se = (sums / block_len).std(axis=0, ddof=1) / np.sqrt(BLOCKS)
    return lam, se, div / duration, intervals


def measure(build, duration=100.0):
    if duration not in TOOLKIT_DURATIONS:
        raise ValueError(f"--duration {duration:g}: bench_lyapunov runs "
                         f"{', '.join(f'{d:g}' for d in TOOLKIT_DURATIONS)} s")
    (lam, se, mean_div, intervals), wall, cpu = bc.timed(lambda: spectrum(duration))
    res = bc.gbench(build, "bench_lyapunov", "BM_LyapunovC1/dopri5", repetitions=1)
    same = res[f"BM_LyapunovC1/dopri5_{duration:g}s"]
    full = res["BM_LyapunovC1/dopri5_1000s"]
    ours = np.array([same[f"lambda{i + 1}"] for i in range(n)])
    # The exponents near -1/T_u (three degenerate, with a fourth close by)
    # split differently for different initial tangent vectors over a short
    # average: compared as a cluster (its mean), the others one by one.
    a, b = np.sort(ours), np.sort(lam)
    clusters, start = [], 0
    for i in range(1, n + 1):
        if i == n or a[i] - a[i - 1] > 0.5:
            clusters.append((start, i))
            start = i
    single = [abs(a[i] - b[i]) for lo, hi in clusters if hi - lo == 1 for i in [lo]]
    grouped = [(hi - lo, abs(a[lo:hi].mean() - b[lo:hi].mean()), np.max(np.abs(a[lo:hi] - b[lo:hi])))
               for lo, hi in clusters if hi - lo > 1]
    dev = float(max(single))
    work = f"C1 spectrum, 9 exponents, {duration:g} s averaging"
    rows = [{"work": work, "toolkit": "Dopri5 (default)", "cpu_s": same["cpu_s"],
             "wall_s": same["wall_s"], "baseline": "SciPy RK45 + numpy QR",
             "baseline_cpu_s": cpu, "baseline_wall_s": wall, "ratio": cpu / same["cpu_s"]},
            {"work": "C1 spectrum, 9 exponents, 1000 s averaging (`stsp lyapunov --preset C1`)",
             "toolkit": "Dopri5 (default)", "cpu_s": full["cpu_s"], "wall_s": full["wall_s"],
             "baseline": None, "baseline_cpu_s": None, "baseline_wall_s": None, "ratio": None}]
    return {"rows": rows, "exponents_toolkit": ours.tolist(), "exponents_scipy": lam.tolist(),
            "scipy_standard_errors": se.tolist(), "largest_deviation": dev,
            "intervals_scipy": intervals, "intervals_toolkit": int(same["intervals"]),
            "checks": [f"Lyapunov spectra of SciPy and the toolkit ({duration:g} s averaging) "
                       f"agree to {dev:.1e}"
                       + "".join(f"; a cluster of {k} close exponents to {m:.1e} in its mean "
                                 f"({x:.1e} member by member)" for k, m, x in grouped)
                       + f"; QR intervals: SciPy {intervals}, toolkit {int(same['intervals'])}"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?")
    ap.add_argument("--duration", type=float, default=100.0,
                    help="averaging time [s] of both sides: 100 or 1000")
    args = ap.parse_args()
    r = measure(bc.build_dir(args.build), args.duration)
    same, full = r["rows"]
    print(f"SciPy RK45 + numpy QR, C1, {args.duration:g} s averaging: "
          f"{same['baseline_cpu_s']:8.2f} s CPU ({r['intervals_scipy']} intervals)")
    print(f"toolkit Dopri5, {args.duration:g} s averaging: {same['cpu_s']:8.3f} s CPU "
          f"({r['intervals_toolkit']} intervals); SciPy / toolkit = {same['ratio']:.1f}x")
    print(f"toolkit Dopri5, 1000 s averaging: {full['cpu_s']:8.3f} s CPU")
    print("exponent   toolkit        SciPy      SciPy s.e.")
    for i in range(n):
        print(f"  {i + 1}    {r['exponents_toolkit'][i]:+11.6f}  {r['exponents_scipy'][i]:+11.6f}"
              f"  {r['scipy_standard_errors'][i]:9.2e}")
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
