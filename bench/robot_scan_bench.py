#!/usr/bin/python3
"""The robot's phase diagram by adiabatic continuation: `stsp robot-scan` on
a 16 x 16 grid at U_max = 1 (w0 150..300, z0 300..700), settle 100 s and
measure 100 s per point, each line walked up.

The scan runs once on 2 threads, then once more on 1 thread as one shard per
grid line (`--shard l/16`), each shard followed by a single `stsp robot` run
(C1, 500 s), the baseline of simulated seconds per CPU second. The shards
and the baselines alternate because the speed of this shared machine drifts
by more than the 10 % being measured over the minutes a whole 1-thread scan
takes; alternated, both see the same drift. Checks: the merge of the shards
equals the 2-thread table byte for byte (and so the table is the same for 1
and 2 threads and for sharded-and-merged), every cell ran, the scan's
simulated seconds per CPU second against the single runs', the speed-up of
2 threads over 1.

usage: bench/robot_scan_bench.py [BUILD_DIR] [--quick]
"""
import os
import statistics
import sys
import tempfile
from collections import Counter
from pathlib import Path

import bench_common as bc  # first: it selects Debian's Python

FULL = {"w0": (150, 300, 16), "z0": (300, 700, 16), "settle": 100.0, "measure": 100.0,
        "single_t": 500.0}
QUICK = {"w0": (150, 300, 2), "z0": (300, 700, 4), "settle": 10.0, "measure": 10.0,
         "single_t": 50.0}


def grid(lo_hi_n):
    return ":".join(str(v) for v in lo_hi_n)


def read_cells(path):
    """The data rows of a scan file, as dicts."""
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f if not l.startswith("#")]
    cols = lines[0].split(",")
    return [dict(zip(cols, l.split(","))) for l in lines[1:] if l]


def measure(build, quick=False):
    job = QUICK if quick else FULL
    stsp = Path(build) / "tools" / "stsp"
    lines, n_cells = job["w0"][2], job["w0"][2] * job["z0"][2]
    cell_t = job["settle"] + job["measure"]
    base = [stsp, "robot-scan", "--w0", grid(job["w0"]), "--z0", grid(job["z0"]), "--umax", "1",
            "--settle", job["settle"], "--measure", job["measure"], "--direction", "up",
            "--progress", "never"]
    single = [stsp, "robot", "--preset", "C1", "--t-end", job["single_t"]]
    with tempfile.TemporaryDirectory() as tmp:
        whole = os.path.join(tmp, "scan2.csv")
        wall2, cpu2 = bc.run_timed(base + ["--threads", 2, "-o", whole], quiet=True)
        shards, pairs = [], []
        for l in range(1, lines + 1):
            out = os.path.join(tmp, f"shard{l}.csv")
            shard = bc.run_timed(base + ["--threads", 1, "--shard", f"{l}/{lines}", "-o", out],
                                 quiet=True)
            baseline = bc.run_timed(single, quiet=True)
            shards.append(out)
            pairs.append((shard, baseline))
        merged = os.path.join(tmp, "merged.csv")
        bc.run_timed(base + ["--merge"] + shards + ["-o", merged], quiet=True)
        with open(whole) as f, open(merged) as g:
            identical = f.read() == g.read()
        cells = read_cells(merged)
    wall1 = sum(s[0] for s, _ in pairs)
    cpu1 = sum(s[1] for s, _ in pairs)
    single_cpu = sum(b[1] for _, b in pairs)
    single_wall = sum(b[0] for _, b in pairs)
    scan_rate = n_cells * cell_t / cpu1
    single_rate = lines * job["single_t"] / single_cpu
    # Each shard against the baseline run right after it: the spread of
    # these says how much of the total ratio is the machine's drift.
    per_line = [(job["z0"][2] * cell_t / s[1]) / (job["single_t"] / b[1]) for s, b in pairs]
    speedup = wall1 / wall2
    failed = sum(1 for c in cells if c["status"] != "ok")
    modes = Counter(c["mode"] for c in cells)
    label = (f"{lines} x {job['z0'][2]} robot phase diagram (U_max = 1, w0 150..300, "
             f"z0 300..700, settle {job['settle']:g} s + measure {job['measure']:g} s per point)")
    rows = [{"work": label, "toolkit": f"`stsp robot-scan`, 1 thread ({lines} shards)",
             "cpu_s": cpu1, "wall_s": wall1, "baseline": None, "baseline_cpu_s": None,
             "baseline_wall_s": None, "ratio": None},
            {"work": label, "toolkit": "`stsp robot-scan`, 2 threads", "cpu_s": cpu2,
             "wall_s": wall2, "baseline": None, "baseline_cpu_s": None, "baseline_wall_s": None,
             "ratio": None},
            {"work": label, "toolkit": f"`stsp robot-scan`, 1 thread, {scan_rate:.0f} s/s",
             "cpu_s": cpu1, "wall_s": wall1,
             "baseline": f"{lines} × `stsp robot --preset C1 --t-end {job['single_t']:g}`, "
                         f"{single_rate:.0f} s/s",
             "baseline_cpu_s": single_cpu, "baseline_wall_s": single_wall,
             "ratio": scan_rate / single_rate}]
    checks = [
        f"robot-scan {lines} x {job['z0'][2]}: {wall2:.1f} s wall on 2 threads, {wall1:.1f} s "
        f"on 1 ({lines} shards; speed-up {speedup:.2f}); the merged shards and the 2-thread "
        f"table {'identical' if identical else 'DIFFERENT'}; {len(cells)} cells, {failed} "
        "failed; modes " + ", ".join(f"{m or '(none)'} {k}" for m, k in sorted(modes.items())),
        f"robot-scan simulates {scan_rate:.0f} s per CPU second, single `stsp robot` runs "
        f"{single_rate:.0f} s ({100 * (scan_rate / single_rate - 1):+.1f} %; shard by shard "
        f"{100 * (min(per_line) - 1):+.1f} % to {100 * (max(per_line) - 1):+.1f} %, median "
        f"{100 * (statistics.median(per_line) - 1):+.1f} %); on 2 threads "
        f"{n_cells * cell_t / cpu2:.0f} s per CPU second"]
    return {"rows": rows, "checks": checks, "speedup": speedup, "identical": identical,
            "failed": failed}


def main():
    args = [a for a in sys.argv[1:] if a != "--quick"]
    r = measure(bc.build_dir(args[0] if args else None), quick="--quick" in sys.argv)
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
