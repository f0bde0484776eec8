#!/usr/bin/env python3
"""Compiler time and peak memory of every translation unit of a CMake build.

Usage: bench/build/compile_times.py BUILD_DIR [--filter SUBSTRING] [--jobs N]

Reads BUILD_DIR/compile_commands.json (CMAKE_EXPORT_COMPILE_COMMANDS, on in every preset),
recompiles each unit to a scratch object (the build tree is not touched) and prints, slowest
first, user+system seconds and peak resident memory of the compiler, then the totals.
Run it on an otherwise idle machine: the numbers are what one `make test` pays per preset.
"""
import argparse
import json
import os
import resource
import shlex
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor


def measure(entry, scratch):
    args = entry.get("arguments") or shlex.split(entry["command"])
    out = os.path.join(scratch, str(abs(hash(entry["file"]))) + ".o")
    if "-o" in args:
        args = list(args)
        args[args.index("-o") + 1] = out
    # Children's rusage is cumulative per process, so each compile runs in its own helper.
    helper = ("import resource,subprocess,sys;r=subprocess.run(sys.argv[1:]).returncode;"
              "u=resource.getrusage(resource.RUSAGE_CHILDREN);"
              "print(u.ru_utime+u.ru_stime,u.ru_maxrss,r,file=sys.stderr)")
    p = subprocess.run([sys.executable, "-c", helper] + args, cwd=entry["directory"],
                       stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    last = p.stderr.strip().splitlines()[-1].split()
    return float(last[0]), int(last[1]) / 1024.0, int(last[2])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build_dir")
    ap.add_argument("--filter", default="")
    ap.add_argument("--jobs", type=int, default=1)
    a = ap.parse_args()
    with open(os.path.join(a.build_dir, "compile_commands.json")) as f:
        entries = [e for e in json.load(f) if a.filter in e["file"]]
    root = os.path.commonpath([e["file"] for e in entries]) if len(entries) > 1 else ""
    with tempfile.TemporaryDirectory() as scratch, ThreadPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(lambda e: (e["file"], *measure(e, scratch)), entries))
    rows.sort(key=lambda r: -r[1])
    print(f"{'seconds':>8} {'MB':>6}  unit")
    for name, sec, mb, rc in rows:
        flag = "" if rc == 0 else "  (failed)"
        print(f"{sec:8.1f} {mb:6.0f}  {os.path.relpath(name, root) if root else name}{flag}")
    print(f"{sum(r[1] for r in rows):8.1f} {max(r[2] for r in rows):6.0f}  total of {len(rows)} units")


if __name__ == "__main__":
    main()
