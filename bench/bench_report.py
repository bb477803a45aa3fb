#!/usr/bin/python3
"""The table of bench/run_all.sh, from its JSON: printed by run_all, and
written into docs/benchmarks.md between the markers

    <!-- bench/run_all.sh: begin -->
    <!-- bench/run_all.sh: end -->

(everything between them is replaced), with the figure of the network
scaling into docs/figures/network_scaling.png; the table of the issues'
targets (bench/targets.py) goes into README.md between

    <!-- bench/run_all.sh targets: begin -->
    <!-- bench/run_all.sh targets: end -->

usage: bench/bench_report.py RESULTS_JSON [--doc docs/benchmarks.md] [--readme README.md]
                             [--figure PNG]
"""
import argparse
import json
import sys
from pathlib import Path

import bench_common as bc  # first: it selects Debian's Python
import targets

BEGIN, END = "<!-- bench/run_all.sh: begin -->", "<!-- bench/run_all.sh: end -->"
TARGETS_BEGIN = "<!-- bench/run_all.sh targets: begin -->"
TARGETS_END = "<!-- bench/run_all.sh targets: end -->"
SECTIONS = ["integrate", "orbit", "lyapunov", "scan", "continuation", "robot", "robot-scan"]


def fmt_time(s):
    if s is None:
        return "—"
    if s < 1e-3:
        return f"{s * 1e6:.1f} µs"
    if s < 1:
        return f"{s * 1e3:.3g} ms"
    return f"{s:.3g} s"


def fmt_ratio(r):
    return "—" if r is None else (f"{r:.0f}×" if r >= 100 else f"{r:.3g}×")


def markdown(results):
    m = results["machine"]
    out = [f"Measured {m['date']} at commit {m['commit']} on {m['cores']} cores ({m['cpu']}), "
           f"load average {' / '.join(map(str, results['load_before']))} before and "
           f"{' / '.join(map(str, results['load_after']))} after (1, 5, 15 min); "
           f"{results['elapsed_s']:.0f} s in all. Python {m['python']}, NumPy {m['numpy']}, "
           f"SciPy {m['scipy']}."
           + (" **Quick mode (smoke test): not the documented figures.**"
              if results.get("quick") else ""), "",
           "| work | toolkit | CPU | wall | baseline | baseline CPU | baseline / toolkit (CPU) |",
           "|---|---|---|---|---|---|---|"]
    for key in SECTIONS:
        sec = results["sections"].get(key)
        if not sec:
            continue
        for r in sec["rows"]:
            out.append(f"| {r['work']} | {r['toolkit']} | {fmt_time(r['cpu_s'])} | "
                       f"{fmt_time(r['wall_s'])} | {r['baseline'] or '—'} | "
                       f"{fmt_time(r['baseline_cpu_s'])} | {fmt_ratio(r['ratio'])} |")
    net = results["sections"].get("network")
    if net:
        ns = sorted({n for s in net["series"] for n in s["n"]})
        out += ["", "CPU time per simulated second (Floquet: per call; orbit: per period) "
                "against the number of neurons N; the exponent of N is the least-squares slope "
                "of log cost against log N over N ≥ 30:", "",
                "| network of N neurons | " + " | ".join(f"N = {n}" for n in ns)
                + " | exponent of N |", "|---|" + "---|" * (len(ns) + 1)]
        for s in net["series"]:
            cost = dict(zip(s["n"], s["cpu_s"]))
            exp = "—" if s["exponent"] is None else f"{s['exponent']:.2f}"
            out.append(f"| {s['label']} | "
                       + " | ".join(fmt_time(cost.get(n)) for n in ns) + f" | {exp} |")
    goals = targets.markdown(results)
    if goals:
        out += ["", goals]
    out += ["", "Checks of the same run:", ""]
    for key in SECTIONS + ["network"]:
        for c in results["sections"].get(key, {}).get("checks", []):
            out.append(f"* {c}")
    return "\n".join(out)


def rewrite_doc(doc, text, begin=BEGIN, end=END):
    s = Path(doc).read_text()
    if begin not in s or end not in s:
        sys.exit(f"bench: {doc} has no '{begin}' ... '{end}' section to rewrite")
    head, rest = s.split(begin, 1)
    _, tail = rest.split(end, 1)
    # Through a temporary file: an interrupted rewrite leaves the page whole.
    tmp = Path(f"{doc}.tmp")
    tmp.write_text(f"{head}{begin}\n{text}\n{end}{tail}")
    tmp.replace(doc)


def rewrite_readme(readme, results):
    rewrite_doc(readme, targets.markdown(results), TARGETS_BEGIN, TARGETS_END)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--doc", default=str(bc.ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--readme", default=str(bc.ROOT / "README.md"))
    ap.add_argument("--figure", default=str(bc.ROOT / "docs" / "figures" / "network_scaling.png"))
    args = ap.parse_args()
    results = json.loads(Path(args.results).read_text())
    rewrite_doc(args.doc, markdown(results))
    rewrite_readme(args.readme, results)
    if "network" in results["sections"]:
        import network_scaling
        Path(args.figure).parent.mkdir(parents=True, exist_ok=True)
        network_scaling.plot(results["sections"]["network"], args.figure)


if __name__ == "__main__":
    main()
