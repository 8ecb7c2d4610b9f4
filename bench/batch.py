#!/usr/bin/env python3
"""Batch throughput on the flexible hitch, side by side in one run (docs/performance.md):

1. in-process batch (softbot.batch) on 1 and 2 threads: target sets per second, per core;
2. the CLI one process per target set (`softbot compile --format json`) against one
   `softbot batch` process for the same target sets;
3. the Python call overhead of softbot.compile against the same job solved in Rust.

    python bench/batch.py [--jobs 2000] [--cli-jobs 40] [--binary target/release/softbot]

Needs the package installed (`pip install .`) and a release binary (`cargo build --release`).
Target sets are within +-3 % of the paper's Table 2 (all reachable), 16 starts each.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import statistics
import subprocess
import tempfile
import time

import softbot

ROOT = pathlib.Path(__file__).resolve().parents[1]
SPEC = str(ROOT / "specs" / "flexible_hitch.softbot")


def jobs(n: int) -> list:
    out = []
    for i in range(n):
        s = 0.97 + 0.06 * i / max(1, n)
        out.append({"id": i, "targets": {"mass": f"{20.6 * s}g", "Ixx": f"{2.81 * s}e-6kg*m^2"}})
    return out


def per_second(n: int, seconds: float) -> float:
    return n / seconds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--jobs", type=int, default=2000)
    ap.add_argument("--cli-jobs", type=int, default=40)
    ap.add_argument("--binary", default=str(ROOT / "target" / "release" / "softbot"))
    args = ap.parse_args()
    print(f"flexible hitch, 16 starts per target set; load average {os.getloadavg()[0]:.1f}")

    work = jobs(args.jobs)
    rate, cpu = {}, {}
    for threads in (1, 2):
        t, c = time.perf_counter(), time.process_time()
        results = softbot.batch(SPEC, work, threads=threads)
        rate[threads] = per_second(len(work), time.perf_counter() - t)
        cpu[threads] = per_second(len(work), time.process_time() - c)
        assert all(r["met"] for r in results), "every target set here is reachable"
    # Per CPU-second: what one core does when it is not shared (the machine may be loaded).
    print(f"{'in-process batch':42} {'target sets/s':>14} {'per core':>10} {'per CPU-s':>10}")
    print(f"{'  1 thread':42} {rate[1]:14.1f} {rate[1]:10.1f} {cpu[1]:10.1f}")
    print(f"{'  2 threads':42} {rate[2]:14.1f} {rate[2] / 2:10.1f} {cpu[2]:10.1f}")
    print(f"  -> 2 threads / 1 thread: {rate[2] / rate[1]:.2f}x")
    print(f"  -> 1e5 target sets on 2 threads: {1e5 / rate[2]:.0f} s")

    few = work[: args.cli_jobs]
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        for j in few:
            cmd = [args.binary, "compile", SPEC, "-o", d, "--format", "json"]
            for k, v in j["targets"].items():
                cmd += ["--target", f"{k}={v}"]
            subprocess.run(cmd, check=True, capture_output=True)
        cli = per_second(len(few), time.perf_counter() - t)
    lines = "".join(json.dumps(j) + "\n" for j in few)
    t = time.perf_counter()
    subprocess.run([args.binary, "batch", SPEC, "-j", "1"], input=lines.encode(), check=True, capture_output=True)
    batch_cli = per_second(len(few), time.perf_counter() - t)
    print(f"{'CLI, ' + str(len(few)) + ' target sets, 1 core':42} {'target sets/s':>14}")
    print(f"{'  one `softbot compile` process per set':42} {cli:14.1f}")
    print(f"{'  one `softbot batch -j 1` process':42} {batch_cli:14.1f}")
    print(f"  -> batch / one process per set: {batch_cli / cli:.2f}x")

    # CPU time (this process, all threads), alternating the two calls: robust to a loaded
    # machine, where wall-clock medians mostly measure the other jobs.
    one = work[0]
    inside, outside = [], []
    for _ in range(60):
        c = time.process_time()
        softbot.batch(SPEC, [one], threads=1)
        inside.append(time.process_time() - c)
        c = time.process_time()
        softbot.compile(SPEC, targets=one["targets"])
        outside.append(time.process_time() - c)
    solve, call = statistics.median(inside), statistics.median(outside)
    print(f"{'one target set from Python (median of 60)':42} {'CPU ms':>14}")
    print(f"{'  softbot.batch of one job (solve + report)':42} {solve * 1e3:14.2f}")
    print(f"{'  softbot.compile(...), the full report':42} {call * 1e3:14.2f}")
    print(f"  -> compile's overhead over the job (report.json in full, JSON both ways): {(call - solve) / solve * 100:.1f} %")


if __name__ == "__main__":
    main()
