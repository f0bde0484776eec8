#!/usr/bin/env python3
"""Times the same benchmarks in two builds of gapless-bench, alternating, and prints one table.

    bench/build/before_after.py BEFORE/gapless-bench AFTER/gapless-bench [--filter REGEX] [--rounds 3]

Each round runs BEFORE, then AFTER (Google Benchmark, --benchmark_format=json); a benchmark's
figure is the fastest CPU time over the rounds (the least disturbed; the slowest is shown
beside it), so a slow minute of the machine hits both sides. Only benchmarks present in both builds are listed; ratio = after / before (below 1:
faster now). Build both with the `bench` preset (-O3 -march=native) on the same machine.
"""
import argparse
import json
import subprocess
import sys


def run(binary, pattern):
    out = subprocess.run([binary, f"--benchmark_filter={pattern}", "--benchmark_format=json"],
                         check=True, capture_output=True, text=True).stdout
    return {b["name"]: b["cpu_time"] * {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[b["time_unit"]]
            for b in json.loads(out)["benchmarks"] if b.get("run_type", "iteration") == "iteration"}


def pretty(seconds):
    for unit, scale in (("s", 1.0), ("ms", 1e-3), ("µs", 1e-6)):
        if seconds >= scale:
            return f"{seconds / scale:.3g} {unit}"
    return f"{seconds / 1e-9:.3g} ns"


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("before")
    p.add_argument("after")
    p.add_argument("--filter", default=".")
    p.add_argument("--rounds", type=int, default=3)
    a = p.parse_args()
    times = {"before": {}, "after": {}}
    for k in range(a.rounds):
        for side, binary in (("before", a.before), ("after", a.after)):
            print(f"round {k + 1}/{a.rounds}: {side}", file=sys.stderr)
            for name, t in run(binary, a.filter).items():
                times[side].setdefault(name, []).append(t)
    print("| benchmark | before (slowest) | after (slowest) | after / before |")
    print("|---|---|---|---|")
    for name in times["before"]:
        if name not in times["after"]:
            continue
        b, n = times["before"][name], times["after"][name]
        print(f"| `{name}` | {pretty(min(b))} ({pretty(max(b))}) | {pretty(min(n))} ({pretty(max(n))}) | "
              f"{min(n) / min(b):.2f} |")
    gone = sorted(set(times["before"]) - set(times["after"]))
    new = sorted(set(times["after"]) - set(times["before"]))
    if gone:
        print(f"\nonly before: {', '.join(gone)}")
    if new:
        print(f"\nonly after: {', '.join(new)}")


if __name__ == "__main__":
    main()
