#!/usr/bin/env python3
"""Prints a Markdown table of Google Benchmark results (--benchmark_format=json), with the speed-up of every
BM_PlanningStep/<scenario> and BM_PlanningStepAllVerdicts/<scenario> over BM_PlanningStepReference/<scenario>
measured in the same run.

    build/bench/tentacles_bench --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true \\
        --benchmark_report_aggregates_only=true --benchmark_format=json > bench.json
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
    # By name: --benchmark_enable_random_interleaving runs (and writes) them in a random order.
    for name, b in sorted(rows.items()):
        print(f"| `{name}` | {b['real_time']:.4g} | {b['time_unit']} |")
    print()
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3, "s": 1e6}

    def microseconds(name):
        b = rows.get(name)
        return b["real_time"] * scale[b["time_unit"]] if b else None

    print("| scenario | step (until chosen) | step (all verdicts) | reference step | speed-ups |")
    print("|---|---|---|---|---|")
    for name in sorted(rows):
        if not name.startswith("BM_PlanningStep/"):
            continue
        scenario = name.split("/", 1)[1]
        fast = microseconds(name)
        every = microseconds("BM_PlanningStepAllVerdicts/" + scenario)
        slow = microseconds("BM_PlanningStepReference/" + scenario)
        if slow is None:
            continue
        every_text = f"{every:.4g} µs" if every else "-"
        ratios = f"{slow / fast:.0f}x" + (f", {slow / every:.0f}x" if every else "")
        print(f"| {scenario} | {fast:.4g} µs | {every_text} | {slow:.4g} µs | {ratios} |")

if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: bench-report.py BENCH.json")
    main(sys.argv[1])
