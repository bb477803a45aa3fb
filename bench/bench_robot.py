#!/usr/bin/python3
"""Real-time factors of the robot (simulated seconds per CPU second, one
core) from bench_robot: the closed loop on open ground (C1) and in the maze
(chaos-U4), each next to its in-process baseline: the same world driven by
the slider forces the loop applied, recorded before the timing, network and
sensors off, which is the loop's physics bit for bit. There is no SciPy
counterpart of a rigid-body engine, so the baseline is ODE itself; "loop /
physics cost" is what the network, the sensors and the bookkeeping add.

Two measures of that cost:
* time (the figure): loop and replay interleaved in one process
  (BM_*Paired: 24 pairs, alternating which runs first), the median of the
  pairs' CPU-time ratios with their quartiles and extremes; on a shared
  machine single runs scatter by 10-20 %, pairs see the same drift;
* instructions: the instructions executed by one 10 s run of each
  (valgrind's callgrind, counting only bench_robot's run_world), which no
  neighbour disturbs; left out when valgrind is not installed, and in
  --quick runs.

usage: bench/bench_robot.py [BUILD_DIR] [--no-instructions]
"""
import json
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import bench_common as bc  # first: it selects Debian's Python

WORLDS = [("OpenGround", "BM_OpenGroundC1", "open ground, C1"),
          ("Maze", "BM_MazeChaosU4", "maze (`data/maze.txt`), chaos-U4")]


def instructions(build, name):
    """Instructions executed per iteration of benchmark `name` (one 10 s
    run), counted by callgrind inside run_world only: World set-up, the
    steps and tear-down, not the recording of the replayed forces nor
    Google Benchmark's own work."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "callgrind.out"
        cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
               "--toggle-collect=*run_world*", str(Path(build) / "bench" / "bench_robot"),
               f"--benchmark_filter=^{name}$", "--benchmark_min_time=0.01",
               "--benchmark_format=json"]
        res = subprocess.run(cmd, check=True, capture_output=True, text=True)
        iterations = json.loads(res.stdout)["benchmarks"][0]["iterations"]
        totals = re.search(r"^(?:totals|summary):\s*(\d+)", out.read_text(), re.M)
        return int(totals.group(1)) / iterations


def measure(build, quick=False, count_instructions=True):
    # The pairs are their own repetitions: one run of the paired benchmarks.
    res = bc.gbench(build, "bench_robot", "Paired", repetitions=1)
    res.update(bc.gbench(build, "bench_robot", "BM_OpenGroundC1$|BM_OpenGroundC1Lyapunov",
                         repetitions=1 if quick else 3))
    count = count_instructions and not quick and shutil.which("valgrind") is not None
    rows, checks = [], []
    for env, loop_name, label in WORLDS:
        pr = res[f"BM_{env}Paired"]
        loop_s, plain_s, n = pr["loop_cpu_s"], pr["replay_cpu_s"], int(pr["pairs"])
        # One run simulates 10 s: the real-time factor is 10 s over its CPU
        # time (the median of the interleaved runs).
        rows.append({"work": f"robot, {label}, 10 s simulated",
                     "toolkit": f"closed loop, {10.0 / loop_s:.0f}× real time",
                     "cpu_s": loop_s, "wall_s": pr["loop_wall_s"],
                     "baseline": f"its physics (forces replayed), {10.0 / plain_s:.0f}× real time",
                     "baseline_cpu_s": plain_s, "baseline_wall_s": pr["replay_wall_s"],
                     "ratio": 1.0 / pr["ratio_median"],
                     "loop_over_replay": {k: pr[f"ratio_{k}"]
                                          for k in ("median", "q1", "q3", "min", "max")},
                     "pairs": n,
                     "realtime_factor": 10.0 / loop_s,
                     "baseline_realtime_factor": 10.0 / plain_s})
        line = (f"{label}: closed loop {10.0 / loop_s:.0f}x real time, physics alone (forces "
                f"replayed) {10.0 / plain_s:.0f}x; the loop costs {pr['ratio_median']:.3f} times "
                f"the physics ({100 * (pr['ratio_median'] - 1):+.1f} %; median of {n} "
                f"interleaved pairs, quartiles {pr['ratio_q1']:.3f}-{pr['ratio_q3']:.3f}, "
                f"extremes {pr['ratio_min']:.3f}-{pr['ratio_max']:.3f})")
        if count:
            il, ir = instructions(build, loop_name), instructions(build, f"BM_{env}Replay")
            rows[-1]["instructions"] = {"loop": il, "replay": ir}
            line += (f"; instructions {il / 1e6:.1f} M against {ir / 1e6:.1f} M, "
                     f"{il / ir:.4f} times ({100 * (il / ir - 1):+.2f} %)")
        checks.append(line)
    ly, loop = res["BM_OpenGroundC1Lyapunov"], res["BM_OpenGroundC1"]
    rows.append({"work": "robot, open ground, C1, 10 s simulated, with `--lyapunov`",
                 "toolkit": f"closed loop + Lyapunov, {10.0 / ly['cpu_s']:.0f}× real time",
                 "cpu_s": ly["cpu_s"], "wall_s": ly["wall_s"],
                 "baseline": f"closed loop alone, {10.0 / loop['cpu_s']:.0f}× real time",
                 "baseline_cpu_s": loop["cpu_s"], "baseline_wall_s": loop["wall_s"],
                 "ratio": loop["cpu_s"] / ly["cpu_s"]})
    checks.append(f"open ground, C1: the closed-loop Lyapunov exponent costs "
                  f"{ly['cpu_s'] / loop['cpu_s']:.2f} times the plain run")
    return {"rows": rows, "checks": checks}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    r = measure(bc.build_dir(args[0] if args else None),
                count_instructions="--no-instructions" not in sys.argv[1:])
    for c in r["checks"]:
        print(c)


if __name__ == "__main__":
    main()
