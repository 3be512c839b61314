#!/usr/bin/env python3
"""Runs every benchmark of build/bench/manifest.txt; prints each figure as
`BENCH <name> <value> <unit>` and writes them all to build/bench/results.json.

A Google Benchmark named NAME__LIB is the baseline library LIB doing the work of NAME in the
same run: the wrapper also prints `BENCH NAME_speedup_vs_LIB <baseline time / ours> x`.

Usage: bench.py BUILD_DIR [FILTER]   (FILTER: a substring of the benchmark names to keep)
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile

UNITS = {"ns": "ns", "us": "us", "ms": "ms", "s": "s"}


def gbench(exe, results):
    with tempfile.NamedTemporaryFile(suffix=".json") as out:
        proc = subprocess.run([exe, "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true",
                               f"--benchmark_out={out.name}", "--benchmark_out_format=json"],
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if proc.returncode != 0:
            sys.exit(f"mc: benchmark {exe} failed:\n{proc.stderr}")
        data = json.load(open(out.name))
    for b in data["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = re.sub(r"[^A-Za-z0-9_]+", "_", b["run_name"]).strip("_")
        results.append((name, b["real_time"], UNITS.get(b["time_unit"], b["time_unit"])))
        for key, value in b.items():  # user counters, e.g. ratios to a baseline
            if key.startswith("ratio_") or key.startswith("count_"):
                results.append((f"{name}_{key}", value, "x" if key.startswith("ratio_") else "1"))


def add_speedups(results, start):
    times = {name: (value, unit) for name, value, unit in results[start:]}
    for name, (value, unit) in list(times.items()):
        if "__" not in name:
            continue
        ours, lib = name.split("__", 1)
        if ours in times and times[ours][1] == unit and times[ours][0] > 0:
            results.append((f"{ours}_speedup_vs_{lib}", value / times[ours][0], "x"))


# `BENCH <name> <value> <unit>`: a name of letters, digits and underscores, a finite number, a unit
# without spaces (N_s, %, x, 1, ms, ...).
BENCH_LINE = re.compile(r"^BENCH ([A-Za-z0-9_]+) (\S+) (\S+)$")


class BenchLineError(ValueError):
    pass


def parse_bench_line(line):
    """(name, value, unit) of a BENCH line, None for any other line; BenchLineError, quoting the
    line, for a line that starts with BENCH but is not of the form."""
    text = line.rstrip("\n")
    if not text.startswith("BENCH"):
        return None
    m = BENCH_LINE.match(text)
    if not m:
        raise BenchLineError(f"not of the form 'BENCH <name> <value> <unit>': {text!r}")
    try:
        value = float(m.group(2))
    except ValueError:
        raise BenchLineError(f"the value is not a number: {text!r}") from None
    if value != value or value in (float("inf"), float("-inf")):
        raise BenchLineError(f"the value is not finite: {text!r}")
    return m.group(1), value, m.group(3)


def lines(command, results):
    proc = subprocess.run(command, shell=True, stdout=subprocess.PIPE, text=True)
    for line in proc.stdout.splitlines():
        parsed = parse_bench_line(line)
        if parsed:
            results.append(parsed)
    if proc.returncode != 0:
        sys.exit(f"mc: benchmark command failed with exit code {proc.returncode}: {command}")


def main():
    build = sys.argv[1]
    keep = sys.argv[2] if len(sys.argv) > 2 else ""
    results = []
    for entry in open(os.path.join(build, "bench", "manifest.txt")).read().splitlines():
        if not entry.strip():
            continue
        kind, command = entry.split("\t", 1)
        if keep and keep not in command:
            continue
        start = len(results)
        if kind == "gbench":
            gbench(shlex.split(command)[0], results)
            add_speedups(results, start)
        else:
            try:
                lines(command, results)
            except BenchLineError as e:
                sys.exit(f"mc: bench: {e} (from {command})")
        for name, value, unit in results[start:]:
            print(f"BENCH {name} {value:.6g} {unit}", flush=True)
    with open(os.path.join(build, "bench", "results.json"), "w") as f:
        json.dump([{"name": n, "value": v, "unit": u} for n, v, u in results], f, indent=1)
    print(f"mc: {len(results)} figures in {os.path.join(build, 'bench', 'results.json')}")


if __name__ == "__main__":
    main()
