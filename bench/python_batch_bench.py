#!/usr/bin/env python3
"""The Python batch call's cost per sample beside the C++ tracker's, on BROAD 07 in memory (52,518
samples), in every mode: imutrack.track() over numpy arrays against tracker_modes_bench's
tracker_update_* (Tracker::update over the same trial). Pin it: taskset -c 1.
    PYTHONPATH=build/python taskset -c 1 /usr/bin/python3 bench/python_batch_bench.py
"""
import json
import os
import pathlib
import subprocess
import time

import imutrack

root = pathlib.Path(__file__).resolve().parents[1]
build = pathlib.Path(os.environ.get("IMUTRACK_BUILD_DIR", root / "build"))
log = imutrack.read_sample_log(str(root / "recordings/broad/07_undisturbed_fast_rotation_B.csv.gz"))
n = len(log["t"])

cpp = json.loads(subprocess.run(
    [str(build / "bench/tracker_modes_bench"), "--benchmark_format=json",
     "--benchmark_filter=tracker_update_(gyro|6d|9d)/", "--benchmark_repetitions=5",
     "--benchmark_report_aggregates_only=true"], check=True, capture_output=True, text=True).stdout)
cpp_ns = {b["run_name"].split("/")[0].replace("tracker_update_", ""): b["cpu_time"]
          for b in cpp["benchmarks"] if b["aggregate_name"] == "median"}

print(f"{'mode':5} {'python track() ns/sample':>25} {'C++ update ns/sample':>21} {'ratio':>6}")
for mode in ("gyro", "6d", "9d"):
    params = imutrack.TrackerParams()
    params.mode = mode
    accel = log["accel"] if mode != "gyro" else None
    mag = log["mag"] if mode == "9d" else None
    best = float("inf")
    for _ in range(7):
        start = time.perf_counter()
        imutrack.track(log["t"], log["gyro"], accel, mag, params)
        best = min(best, time.perf_counter() - start)
    ns = best / n * 1e9
    print(f"{mode:5} {ns:25.1f} {cpp_ns[mode]:21.1f} {ns / cpp_ns[mode]:6.2f}")
