#!/usr/bin/python3
"""The robot's phase diagram by adiabatic continuation: `stsp robot-scan` on
a 16 x 16 grid at U_max = 1 (w0 150..300, z0 300..700), settle 100 s and
measure 100 s per point, each line walked up, on 2 threads and on 1, next to
a single `stsp robot` run (C1, 1000 s) as the baseline of simulated seconds
per CPU second. Checks: the two tables are identical, every cell ran, the
scan's simulated seconds per CPU second against the single run's, the
speed-up of 2 threads over 1.

usage: bench/robot_scan_bench.py [BUILD_DIR] [--quick]
"""
import os
import sys
import tempfile
from collections import Counter
from pathlib import Path

import bench_common as bc  # first: it selects Debian's Python

FULL = {"w0": (150, 300, 16), "z0": (300, 700, 16), "settle": 100.0, "measure": 100.0,
        "single_t": 1000.0}
QUICK = {"w0": (150, 300, 2), "z0": (300, 700, 4), "settle": 10.0, "measure": 10.0,
         "single_t": 100.0}


def grid(lo_hi_n):
    return ":".join(str(v) for v in lo_hi_n)


def read_cells(path):
    """(header lines, data rows as dicts) of a scan file."""
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if not l.startswith("#")]
    cols = lines[0].split(",")
    return [dict(zip(cols, l.split(","))) for l in lines[1:] if l]


def measure(build, quick=False):
    job = QUICK if quick else FULL
    stsp = Path(build) / "tools" / "stsp"
    n_cells = job["w0"][2] * job["z0"][2]
    simulated = n_cells * (job["settle"] + job["measure"])
    base = [stsp, "robot-scan", "--w0", grid(job["w0"]), "--z0", grid(job["z0"]), "--umax", "1",
            "--settle", job["settle"], "--measure", job["measure"], "--direction", "up",
            "--progress", "never"]
    runs, tables = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for threads in (2, 1):
            out = os.path.join(tmp, f"scan{threads}.csv")
            wall, cpu = bc.run_timed(base + ["--threads", threads, "-o", out], quiet=True)
            runs[threads] = (wall, cpu)
            with open(out) as f:
                tables[threads] = f.read()
        cells = read_cells(os.path.join(tmp, "scan1.csv"))
    single_wall, single_cpu = bc.run_timed([stsp, "robot", "--preset", "C1", "--t-end",
                                            job["single_t"]], quiet=True)
    scan_rate = simulated / runs[1][1]
    single_rate = job["single_t"] / single_cpu
    speedup = runs[1][0] / runs[2][0]
    failed = sum(1 for c in cells if c["status"] != "ok")
    modes = Counter(c["mode"] for c in cells)
    label = (f"{job['w0'][2]} x {job['z0'][2]} robot phase diagram (U_max = 1, w0 150..300, "
             f"z0 300..700, settle {job['settle']:g} s + measure {job['measure']:g} s per point)")
    rows = [{"work": label, "toolkit": f"`stsp robot-scan`, {threads} thread{'s' * (threads > 1)}",
             "cpu_s": runs[threads][1], "wall_s": runs[threads][0], "baseline": None,
             "baseline_cpu_s": None, "baseline_wall_s": None, "ratio": None}
            for threads in (1, 2)]
    rows += [{"work": label, "toolkit":
             f"`stsp robot-scan`, {scan_rate:.0f} s/s", "cpu_s": runs[1][1],
             "wall_s": runs[1][0], "baseline": f"`stsp robot --preset C1`, {single_rate:.0f} s/s",
             "baseline_cpu_s": single_cpu, "baseline_wall_s": single_wall,
             "ratio": scan_rate / single_rate}]
    checks = [
        f"robot-scan {job['w0'][2]} x {job['z0'][2]}: {runs[2][0]:.1f} s wall on 2 threads, "
        f"{runs[1][0]:.1f} s on 1 (speed-up {speedup:.2f}); tables for 1 and 2 threads "
        f"{'identical' if tables[1] == tables[2] else 'DIFFERENT'}; {len(cells)} cells, "
        f"{failed} failed; modes " + ", ".join(f"{m or '(none)'} {k}" for m, k in
                                              sorted(modes.items())),
        f"robot-scan simulates {scan_rate:.0f} s per CPU second, a single `stsp robot` run "
        f"{single_rate:.0f} s ({100 * (scan_rate / single_rate - 1):+.1f} %)"]
    return {"rows": rows, "checks": checks, "speedup": speedup,
            "identical": tables[1] == tables[2], "failed": failed}


def main():
    args = [a for a in sys.argv[1:] if a != "--quick"]
    r = measure(bc.build_dir(args[0] if args else None), quick="--quick" in sys.argv)
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
