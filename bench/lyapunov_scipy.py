#!/usr/bin/python3
"""Lyapunov baseline: the full spectrum of C1 in SciPy, the computation of
`stsp lyapunov --preset C1` with its defaults (the QR method with the same
adaptive re-orthonormalisation rule on the augmented system (x, q, V), rtol
1e-8, atol 1e-10, 100 s transient, 20 s alignment), next to the toolkit's
bench_lyapunov in the same run.

SciPy runs it twice: with solve_ivp's RK45 (Dormand-Prince 5(4), SciPy's
default and the toolkit's Dopri5), and with DOP853 (Dormand-Prince 8(5,3),
the order of the toolkit's default RKF78). The toolkit's default is set
against both; the faster of the two is the baseline its target is judged
on. Both sides control every component to the tolerances, SciPy the tangent
vectors too, the toolkit these at 50x (RKF78; 20x with Dopri5): the
spectrum is the strict path's to the figures printed.

Both sides run the same job, 1000 s of averaging by default (SciPy needs
a minute or two; --duration 100 for a shorter one). Beside it Dopri5 (the
default before RKF78) with its controls (default; strict: tangents as
tightly as the state; the state alone) and the Lorenz spectrum over 1000 s.
Prints the spectra.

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


def spectrum(duration, method="RK45"):
    x0 = default_start()
    x = solve_ivp(rhs, (0, TRANSIENT), x0, method=method, rtol=RTOL, atol=ATOL).y[:, -1]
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
        sol = solve_ivp(augmented, (t, stop), z0, method=method, rtol=RTOL, atol=ATOL)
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


def _compare(ours, lam):
    """Largest deviation of the singly resolved exponents, and per cluster of
    close ones (the three degenerate near -1/T_u with a fourth close by, which
    split differently for different initial tangent vectors over a finite
    average): (size, deviation of the means, largest member deviation)."""
    a, b = np.sort(ours), np.sort(lam)
    clusters, start = [], 0
    for i in range(1, len(a) + 1):
        if i == len(a) or a[i] - a[i - 1] > 0.5:
            clusters.append((start, i))
            start = i
    single = [abs(a[lo] - b[lo]) for lo, hi in clusters if hi - lo == 1]
    grouped = [(hi - lo, abs(a[lo:hi].mean() - b[lo:hi].mean()),
                np.max(np.abs(a[lo:hi] - b[lo:hi]))) for lo, hi in clusters if hi - lo > 1]
    return float(max(single)), grouped


def _exponents(b, k):
    return np.array([b[f"lambda{i + 1}"] for i in range(k)])


def _row(work, toolkit, b, baseline=None, cpu=None, wall=None):
    return {"work": work, "toolkit": toolkit, "cpu_s": b["cpu_s"], "wall_s": b["wall_s"],
            "baseline": baseline, "baseline_cpu_s": cpu, "baseline_wall_s": wall,
            "ratio": cpu / b["cpu_s"] if cpu else None}


DEFAULT = "RKF78, tangents at 50x tol (default)"
SCIPY = {"RK45": "SciPy RK45 + numpy QR", "DOP853": "SciPy DOP853 + numpy QR"}


def measure(build, duration=None, quick=False):
    """SciPy (RK45 and DOP853) and the toolkit on the same job (C1,
    `duration` s of averaging: 1000, the default of `stsp lyapunov`, or 100
    in the quick mode), Dopri5's controls beside it, and Lorenz over
    1000 s."""
    if duration is None:
        duration = 100.0 if quick else 1000.0
    if duration not in TOOLKIT_DURATIONS:
        raise ValueError(f"--duration {duration:g}: bench_lyapunov runs "
                         f"{', '.join(f'{d:g}' for d in TOOLKIT_DURATIONS)} s")
    scipy = {}
    for method in SCIPY:
        (lam, se, mean_div, intervals), wall, cpu = bc.timed(lambda: spectrum(duration, method))
        scipy[method] = {"lam": lam, "se": se, "intervals": intervals, "wall": wall, "cpu": cpu}
    names = [f"BM_LyapunovC1/rkf78_{duration:g}s"]
    if not quick:
        # Dopri5's paths are compared with the default's at the same 1000 s.
        names += ["BM_LyapunovC1/rkf78_1000s"] if duration != 1000 else []
        names += ["BM_LyapunovC1/dopri5_1000s", "BM_LyapunovC1/dopri5_strict_1000s",
                  "BM_LyapunovC1/dopri5_state_only_1000s", "BM_LyapunovLorenz/rkf78_1000s",
                  "BM_LyapunovLorenz/dopri5_1000s", "BM_LyapunovLorenz/dopri5_strict_1000s"]
    res = bc.gbench(build, "bench_lyapunov", f"^({'|'.join(names)})(/|$)", repetitions=1)
    same = res[names[0]]
    ours = _exponents(same, n)
    work = f"C1 spectrum, 9 exponents, {duration:g} s averaging"
    rows, checks = [], []
    for method, label in SCIPY.items():
        sp = scipy[method]
        rows.append(_row(work + (" (`stsp lyapunov --preset C1`)" if duration == 1000 else ""),
                         DEFAULT, same, label, sp["cpu"], sp["wall"]))
        dev, grouped = _compare(ours, sp["lam"])
        checks.append(f"Lyapunov spectra of {label.split(' +')[0]} and the toolkit "
                      f"({duration:g} s averaging) agree to {dev:.1e}"
                      + "".join(f"; a cluster of {k} close exponents to {m:.1e} in its mean "
                                f"({x:.1e} member by member)" for k, m, x in grouped)
                      + f"; QR intervals: SciPy {sp['intervals']}, toolkit "
                        f"{int(same['intervals'])}")
    best = min(SCIPY, key=lambda m: scipy[m]["cpu"])
    out = {"exponents_toolkit": ours.tolist(),
           "scipy": {m: {"exponents": scipy[m]["lam"].tolist(),
                         "standard_errors": scipy[m]["se"].tolist(),
                         "intervals": scipy[m]["intervals"], "cpu_s": scipy[m]["cpu"]}
                     for m in SCIPY},
           "faster_scipy": best, "intervals_toolkit": int(same["intervals"])}
    if not quick:
        strict = res["BM_LyapunovC1/dopri5_strict_1000s"]
        rk45 = scipy["RK45"]
        for key, label in [("BM_LyapunovC1/dopri5_1000s",
                            "Dopri5, tangents at 20x tol (the default before RKF78)"),
                           ("BM_LyapunovC1/dopri5_strict_1000s", "Dopri5, tangents at tol (strict)"),
                           ("BM_LyapunovC1/dopri5_state_only_1000s",
                            "Dopri5, state-only error control")]:
            b = res[key]
            # Against SciPy only when it ran the same 1000 s.
            rows.append(_row("C1 spectrum, 9 exponents, 1000 s averaging", label, b,
                             *((SCIPY["RK45"], rk45["cpu"], rk45["wall"]) if duration == 1000
                               else ())))
            if key != "BM_LyapunovC1/dopri5_strict_1000s":
                d, g = _compare(_exponents(b, n), _exponents(strict, n))
                checks.append(f"C1, {label}: {int(b['steps'])} steps, {int(b['rhs'])} right-hand "
                              f"sides against the strict path's {int(strict['steps'])}, "
                              f"{int(strict['rhs'])}; exponents within {d:.1e} of it"
                              + "".join(f" (cluster of {k}: means {m:.1e})" for k, m, _ in g))
        default = res["BM_LyapunovC1/rkf78_1000s"]
        mine = _exponents(default, n)
        d, g = _compare(mine, _exponents(strict, n))
        checks.append(f"C1, default (RKF78): {int(default['steps'])} steps, "
                      f"{int(default['rhs'])} right-hand sides; exponents within {d:.1e} of "
                      "Dopri5's strict path"
                      + "".join(f" (cluster of {k}: means {m:.1e})" for k, m, _ in g))
        d, g = _compare(mine, _exponents(res["BM_LyapunovC1/dopri5_1000s"], n))
        checks.append(f"C1, default (RKF78): exponents within {d:.1e} of Dopri5's default path"
                      + "".join(f" (cluster of {k}: means {m:.1e})" for k, m, _ in g))
        lorenz = "Lorenz spectrum, 3 exponents, 1000 s averaging"
        for key, label in [("BM_LyapunovLorenz/rkf78_1000s", DEFAULT),
                           ("BM_LyapunovLorenz/dopri5_1000s",
                            "Dopri5, tangents at 20x tol (the default before RKF78)"),
                           ("BM_LyapunovLorenz/dopri5_strict_1000s",
                            "Dopri5, tangents at tol (strict)")]:
            b = res[key]
            rows.append(_row(lorenz, label, b))
            checks.append(f"Lorenz 1000 s, {label}: exponents "
                          + " ".join(f"{v:+.4f}" for v in _exponents(b, 3))
                          + f", {int(b['steps'])} steps")
    out.update(rows=rows, checks=checks)
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build", nargs="?")
    ap.add_argument("--duration", type=float, default=1000.0,
                    help="averaging time [s] of both sides: 100 or 1000")
    args = ap.parse_args()
    r = measure(bc.build_dir(args.build), args.duration)
    for method, label in SCIPY.items():
        sp = r["scipy"][method]
        print(f"{label}, C1, {args.duration:g} s averaging: {sp['cpu_s']:8.2f} s CPU "
              f"({sp['intervals']} intervals)")
    for row in r["rows"]:
        ratio = f"; {row['baseline']} / toolkit = {row['ratio']:.1f}x" if row["ratio"] else ""
        print(f"{row['work']}, {row['toolkit']}: {row['cpu_s']:8.3f} s CPU{ratio}")
    print("exponent   toolkit      SciPy RK45   SciPy DOP853  RK45 s.e.")
    rk, dop = r["scipy"]["RK45"], r["scipy"]["DOP853"]
    for i in range(n):
        print(f"  {i + 1}    {r['exponents_toolkit'][i]:+11.6f}  {rk['exponents'][i]:+11.6f}"
              f"  {dop['exponents'][i]:+11.6f}  {rk['standard_errors'][i]:9.2e}")
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
