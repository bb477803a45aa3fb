#!/usr/bin/python3
"""The performance targets of the open issues, judged on one run's JSON of
bench/run_all.sh: each target with the figure measured in that run and
whether it is met. bench_report writes the table into README.md (between
its markers) and docs/benchmarks.md, so the README never states a target as
met that the run it quotes does not show.

A target whose section was not run (--only) is left out; one whose row is
missing from a section that ran is reported as "not measured".
"""

SCAN_WORK = "16 x 16 robot phase diagram"


def _row(results, section, work_prefix, toolkit_prefix=""):
    sec = results["sections"].get(section)
    if sec is None:
        return None, False
    for r in sec.get("rows", []):
        if r["work"].startswith(work_prefix) and r["toolkit"].startswith(toolkit_prefix):
            return r, True
    return None, True


def _ms(s):
    return f"{s * 1e3:.3g} ms"


def _s(s):
    return f"{s:.3g} s"


def _pct(x):
    return f"{100 * x:+.1f} %"


def targets(results):
    """Rows (issue, target, measured, verdict): verdict is "met", "missed"
    or "not measured"."""
    out = []

    def add(issue, target, section, work, toolkit, measure):
        row, ran = _row(results, section, work, toolkit)
        if not ran:
            return
        if row is None:
            out.append((issue, target, "—", "not measured"))
            return
        text, ok = measure(row, results["sections"][section])
        out.append((issue, target, text, "met" if ok else "missed"))

    add(15, "C1 cycle + all Floquet multipliers, transient included, < 2 ms", "orbit",
        "C1 cycle + Floquet", "variational equations",
        lambda r, s: (_ms(r["cpu_s"]), r["cpu_s"] < 2e-3))
    def against_scipy(r, s):
        # The default against each SciPy solver of the same run; judged on the
        # faster one (DOP853 is of the default RKF78's order).
        rows = [x for x in s["rows"] if x["work"] == r["work"] and x["toolkit"] == r["toolkit"]
                and x.get("ratio")]
        if not rows:
            return f"{_s(r['cpu_s'])}, no SciPy time", False
        worst = min(rows, key=lambda x: x["ratio"])
        ratios = ", ".join(f"{x['ratio']:.0f}× {x['baseline'].split(' +')[0]}" for x in rows)
        return f"{_s(r['cpu_s'])}: {ratios}", worst["ratio"] >= 200

    add(15, "C1 Lyapunov spectrum, 1000 s: ≥ 200× SciPy (same run; its faster solver)",
        "lyapunov", "C1 spectrum", "RKF78, tangents at 50x tol (default)", against_scipy)
    add(15, "Lorenz Lyapunov spectrum, 1000 s: < 0.1 s", "lyapunov",
        "Lorenz spectrum", "RKF78, tangents at 50x tol (default)",
        lambda r, s: (_ms(r["cpu_s"]), r["cpu_s"] < 0.1))
    def loop_cost(r, s):
        # The time figure is the median of the interleaved pairs' ratios; the
        # instruction counts (callgrind, when valgrind is there) are shown
        # beside it and must meet the target too.
        t = r.get("loop_over_replay", {}).get("median", r["cpu_s"] / r["baseline_cpu_s"])
        text, ok = f"loop / physics {t:.3f} in CPU time", t <= 1.05
        ins = r.get("instructions")
        if ins:
            i = ins["loop"] / ins["replay"]
            text += f", {i:.4f} in instructions"
            ok = ok and i <= 1.05
        return text, ok

    for world in ("open ground", "maze"):
        add(15, f"robot closed loop, {world}: within 5 % of its replayed physics", "robot",
            f"robot, {world}", "closed loop", loop_cost)
    for work in ("simulate, BDF + Krylov", "3 leading Lyapunov", "orbit: one matrix-free Newton"):
        add(15, f"network of N neurons, {work}: cost linear in N (fitted exponent ≤ 1.2)",
            "network", f"network of N neurons: {work}", "",
            lambda r, s: ((f"N^{r['exponent']:.2f} up to N = {r['largest_n']}"
                           if r["exponent"] is not None else
                           f"no exponent fitted (N up to {r['largest_n']})"),
                          r["exponent"] is not None and r["exponent"] <= 1.2))
    add(12, "16 × 16 robot-scan, settle + measure 100 s each, 2 threads: < 120 s wall",
        "robot-scan", SCAN_WORK, "`stsp robot-scan`, 2 threads",
        lambda r, s: (_s(r["wall_s"]), r["wall_s"] < 120))
    add(12, "robot-scan's simulated s per CPU s within 10 % of single `stsp robot` runs",
        "robot-scan", SCAN_WORK, "`stsp robot-scan`, 1 thread,",
        lambda r, s: (_pct(r["ratio"] - 1), abs(r["ratio"] - 1) <= 0.10))
    add(12, "robot-scan on 2 threads ≥ 1.8× faster than on 1", "robot-scan", SCAN_WORK,
        "`stsp robot-scan`, 2 threads",
        lambda r, s: (f"{s['speedup']:.2f}×, tables {'identical' if s['identical'] else 'DIFFERENT'}",
                      s["speedup"] >= 1.8 and s["identical"]))
    for case, work, limit in (("down", "z0 down to the Hopf end", 1.2),
                              ("up", "z0 up to period 20", 0.9)):
        add(13, f"C1 cycle branch, {work}, every special point: ≤ {limit} s (half of AUTO-07p's)",
            "continuation", f"C1 cycle branch, {work}", "collocation, 1/3 of the period",
            lambda r, s, limit=limit: (f"{_s(r['cpu_s'])}, {r['steps']:.0f} steps, "
                                       f"{r['special']:.0f} special and end points",
                                       r["cpu_s"] <= limit))
    return out


def markdown(results):
    rows = targets(results)
    if not rows:
        return ""
    m = results["machine"]
    lines = [f"The open issues' performance targets, judged on the run of {m['date']} at commit "
             f"{m['commit']} ({m['cores']} cores, load average "
             f"{' / '.join(map(str, results['load_before']))} before, "
             f"{' / '.join(map(str, results['load_after']))} after):", "",
             "| issue | target | measured | |", "|---|---|---|---|"]
    if results.get("quick"):
        lines.insert(1, "**Quick mode (smoke test): not the documented figures.**")
    lines += [f"| {i} | {t} | {v} | {verdict} |" for i, t, v, verdict in rows]
    return "\n".join(lines)
