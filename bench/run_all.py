#!/usr/bin/python3
"""Every benchmark docs/benchmarks.md quotes, each next to its baseline in
this one run: prints one table with the machine's load average before and
after, writes it as JSON (BUILD_DIR/bench/results.json) and, unless
--no-docs, rewrites the generated section of docs/benchmarks.md, the
targets table of README.md and the figure docs/figures/network_scaling.png
from that JSON.

Figures are CPU times, the least of a few repetitions (SciPy's too): on a
shared machine the least disturbed one. Only a run on a quiet machine (load
average well under the number of cores) should be committed.

--quick runs the same plumbing on small jobs (one repetition, the 100 s
Lyapunov job, no 100 x 100 scan, networks up to N = 30) in about a minute,
for smoke tests: its figures are not the documented ones, so it never
touches docs/.

usage: bench/run_all.sh BUILD_DIR [--quick] [--no-docs] [--only SECTION,...] [--json FILE]
"""
import argparse
import json
import sys
import time
from pathlib import Path

import bench_common as bc  # first: it selects Debian's Python
import bench_report
import bench_robot
import continuation_bench
import integrate_scipy
import lyapunov_scipy
import network_scaling
import orbit_scipy
import robot_scan_bench
import scan_scipy

SECTIONS = {
    "integrate": integrate_scipy.measure,
    "orbit": orbit_scipy.measure,
    "lyapunov": lyapunov_scipy.measure,
    "scan": scan_scipy.measure,
    "continuation": continuation_bench.measure,
    "robot": bench_robot.measure,
    "robot-scan": robot_scan_bench.measure,
    "network": network_scaling.measure,
}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("build")
    ap.add_argument("--no-docs", action="store_true", help="leave docs/ as it is")
    ap.add_argument("--only", help="comma-separated sections: " + ", ".join(SECTIONS))
    ap.add_argument("--quick", action="store_true",
                    help="small jobs, for smoke tests (implies --no-docs)")
    ap.add_argument("--json", help="where to write the results (default BUILD_DIR/bench/results.json)")
    args = ap.parse_args()
    build = Path(args.build).resolve()
    for exe in ["tools/stsp"] + [f"bench/{t}" for t in ("bench_integrate", "bench_orbit",
                                                        "bench_lyapunov", "bench_robot",
                                                        "bench_network")]:
        if not (build / exe).exists():
            sys.exit(f"bench: {build / exe} is missing; build the project in Release first")
    chosen = list(SECTIONS) if not args.only else args.only.split(",")
    for c in chosen:
        if c not in SECTIONS:
            sys.exit(f"bench: unknown section '{c}' (known: {', '.join(SECTIONS)})")

    results = {"machine": bc.machine(), "build": str(build), "quick": args.quick,
               "load_before": bc.load_average(), "sections": {}}
    t0 = time.perf_counter()
    for name in chosen:
        print(f"bench: {name} ...", file=sys.stderr, flush=True)
        s0 = time.perf_counter()
        results["sections"][name] = SECTIONS[name](build, quick=args.quick)
        results["sections"][name]["elapsed_s"] = time.perf_counter() - s0
    results["elapsed_s"] = time.perf_counter() - t0
    results["load_after"] = bc.load_average()

    out = Path(args.json) if args.json else build / "bench" / "results.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=1) + "\n")
    print(bench_report.markdown(results))
    print(f"\nbench: wrote {out}", file=sys.stderr)
    if not args.no_docs and not args.quick and args.only is None:
        doc = bc.ROOT / "docs" / "benchmarks.md"
        bench_report.rewrite_doc(doc, bench_report.markdown(results))
        bench_report.rewrite_readme(bc.ROOT / "README.md", results)
        fig = bc.ROOT / "docs" / "figures" / "network_scaling.png"
        fig.parent.mkdir(parents=True, exist_ok=True)
        network_scaling.plot(results["sections"]["network"], fig)
        print(f"bench: rewrote {doc.relative_to(bc.ROOT)}, README.md and {fig.relative_to(bc.ROOT)}",
              file=sys.stderr)
    busy = max(results["load_before"][0], results["load_after"][0])
    if busy > 0.5 * (results["machine"]["cores"] or 1):
        print(f"bench: the load average reached {busy} on {results['machine']['cores']} cores; "
              "these figures are not those of a quiet machine", file=sys.stderr)


if __name__ == "__main__":
    main()
