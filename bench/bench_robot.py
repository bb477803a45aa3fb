#!/usr/bin/python3
"""Issue 6: real-time factors of the closed loop (simulated seconds per CPU
second, one core) from bench_robot, and their ratio to the in-process
baseline, the same ODE physics with the controller off. There is no SciPy
counterpart of a rigid-body engine, so the baseline is ODE itself.

usage: /usr/bin/python3 bench/bench_robot.py [BUILD_DIR]
"""
import json
import subprocess
import sys
from pathlib import Path

build = Path(sys.argv[1] if len(sys.argv) > 1 else Path(__file__).resolve().parents[1] / "build")
out = subprocess.run([str(build / "bench" / "bench_robot"), "--benchmark_format=json",
                      "--benchmark_repetitions=3", "--benchmark_report_aggregates_only=true"],
                     check=True, capture_output=True, text=True).stdout
rows = {b["run_name"]: b for b in json.loads(out)["benchmarks"] if b["aggregate_name"] == "median"}
factor = {name: b["realtime_factor"] for name, b in rows.items()}
for env in ("OpenGround", "Maze"):
    loop = next(v for k, v in factor.items() if k.startswith(f"BM_{env}") and "PhysicsOnly" not in k)
    plain = factor[f"BM_{env}PhysicsOnly"]
    print(f"{env:10s} closed loop {loop:7.0f}x real time, physics only {plain:7.0f}x, "
          f"loop / physics-only cost {plain / loop:5.2f}")
target = 200.0
print(f"target >= {target:.0f}x real time: "
      + ("met" if min(factor.values()) >= target else "NOT met"))
