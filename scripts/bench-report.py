#!/usr/bin/env python3
"""Prints a Markdown table of Google Benchmark results (--benchmark_format=json), with the speed-up of every
BM_PlanningStep/<scenario> over BM_PlanningStepReference/<scenario> measured in the same run.

    build/bench/tentacles_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \\
        --benchmark_format=json > bench.json
    scripts/bench-report.py bench.json
"""
import json
import sys


def main(path):
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        name = b["run_name"]
        if b.get("aggregate_name", "median") != "median" and "aggregate_name" in b:
            continue
        rows[name] = b
    print("| case | median | unit |")
    print("|---|---|---|")
    for name, b in rows.items():
        print(f"| `{name}` | {b['real_time']:.4g} | {b['time_unit']} |")
    print()
    print("| scenario | fast step | reference step | speed-up |")
    print("|---|---|---|---|")
    for name, b in rows.items():
        if not name.startswith("BM_PlanningStep/"):
            continue
        scenario = name.split("/", 1)[1]
        reference = rows.get("BM_PlanningStepReference/" + scenario)
        if not reference:
            continue
        scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}
        fast = b["real_time"] * scale[b["time_unit"]]
        slow = reference["real_time"] * scale[reference["time_unit"]]
        print(f"| {scenario} | {fast:.4g} µs | {slow:.4g} µs | {slow / fast:.0f}x |")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: bench-report.py BENCH.json")
    main(sys.argv[1])
