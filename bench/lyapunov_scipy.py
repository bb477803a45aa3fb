#!/usr/bin/python3
"""Issue 4 baseline: the full Lyapunov spectrum of C1 in SciPy, the same
computation as `stsp lyapunov --preset C1` with its defaults (the QR method
with the same adaptive re-orthonormalisation rule, Dormand-Prince 5(4) via
solve_ivp RK45 on the augmented system (x, q, V), rtol 1e-8, atol 1e-10,
100 s transient, 20 s alignment, 1000 s averaging), next to the toolkit's
bench_lyapunov in the same run; prints the time ratio and both spectra.

usage: /usr/bin/python3 bench/lyapunov_scipy.py [BUILD_DIR] [--duration SECONDS]
"""
import argparse
import json
import subprocess
import time
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

ap = argparse.ArgumentParser()
ap.add_argument("build", nargs="?", default=str(Path(__file__).resolve().parents[1] / "build"))
ap.add_argument("--duration", type=float, default=1000.0,
                help="averaging time [s]; the toolkit's benchmark always does 1000 s")
args = ap.parse_args()
build = Path(args.build)

from c1_scipy import N, default_start, jac_parts, rate, rhs, rhs_parts, split  # noqa: E402

n = 3 * N
RTOL, ATOL = 1e-8, 1e-10
TRANSIENT, ALIGN, DURATION, BLOCKS = 100.0, 20.0, args.duration, 20
MAX_INTERVAL, LOG_TARGET = 1.0, np.log(1e3)


def augmented(t, z):
    x, u, phi = split(z[:n])
    y = rate(x)
    J = jac_parts(x, u, phi, y)
    V = z[n + 1:].reshape(n, n)
    return np.concatenate([rhs_parts(x, u, phi, y), [np.trace(J)], (J @ V).ravel()])


def spectrum():
    x0 = default_start()
    x = solve_ivp(rhs, (0, TRANSIENT), x0, method="RK45", rtol=RTOL, atol=ATOL).y[:, -1]
    # The same seeded start is not needed: the spectrum does not depend on it.
    Q = np.linalg.qr(np.random.default_rng(1).standard_normal((n, n)))[0]
    t, h = TRANSIENT, 0.01
    t_avg0 = TRANSIENT + ALIGN
    t_end = t_avg0 + DURATION
    block_len = DURATION / BLOCKS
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
    lam = sums.sum(axis=0) / DURATION
    se = (sums / block_len).std(axis=0, ddof=1) / np.sqrt(BLOCKS)
    return lam, se, div / DURATION, intervals


t0, c0 = time.perf_counter(), time.process_time()
lam, se, mean_div, intervals = spectrum()
scipy_s, scipy_cpu = time.perf_counter() - t0, time.process_time() - c0

out = subprocess.run([str(build / "bench" / "bench_lyapunov"), "--benchmark_format=json",
                      "--benchmark_filter=BM_LyapunovC1/dopri5_1000s/"],
                     check=True, capture_output=True, text=True).stdout
b = json.loads(out)["benchmarks"][0]
ours_s = b["real_time"] / 1e3 if b["time_unit"] == "ms" else b["real_time"] / 1e9
ours_cpu = b["cpu_time"] / 1e3 if b["time_unit"] == "ms" else b["cpu_time"] / 1e9
ours = np.array([b[f"lambda{i + 1}"] for i in range(n)])

print(f"SciPy RK45 + numpy QR, C1, {DURATION:g} s averaging: {scipy_s:8.2f} s wall, "
      f"{scipy_cpu:.2f} s CPU ({intervals} intervals)")
print(f"toolkit Dopri5 (bench_lyapunov), 1000 s averaging:  {ours_s:8.3f} s wall, "
      f"{ours_cpu:.3f} s CPU ({int(b['intervals'])} intervals)")
scale = 1000.0 / DURATION
print(f"SciPy / toolkit (same model time) = {scipy_s * scale / ours_s:7.1f}x wall, "
      f"{scipy_cpu * scale / ours_cpu:7.1f}x CPU")
print("exponent   toolkit        SciPy      SciPy s.e.")
for i in range(n):
    print(f"  {i + 1}    {ours[i]:+11.6f}  {lam[i]:+11.6f}  {se[i]:9.2e}")
print(f"SciPy: sum {lam.sum():.8f}, mean divergence {mean_div:.8f}")
