#!/usr/bin/env python3
"""Runs one Google Benchmark program of two builds alternately and prints the ratio table
that docs/benchmarks.md asks for ("measured side by side in one run").

The speed goals are ratios against the code they were set on, and these machines are shared
and change between days: only figures of the same minutes compare. Build the old code once,
e.g. `git worktree add --detach OLD aebad12 && cmake -S OLD -B OLD/build
-DCMAKE_BUILD_TYPE=Release && cmake --build OLD/build --target bench_grid bench_sim`, then:

usage: python3 scripts/bench-against.py OLD/build build bench_grid [--filter REGEX]
           [--rounds 3] [--core 0] [--min-time 2] [--counter NAME]

Each round runs the old program, then the new one, pinned to one core (`taskset -c CORE`
when taskset exists). The figure of a benchmark is its counter NAME (default: the
`items_per_second` rate, else the first user counter), per CPU second as Google Benchmark
reports rates. The table: every round's figure on each side and the ratio of the medians.
"""
import argparse, json, os, shutil, statistics, subprocess, sys


def run_once(program, args):
    cmd = [program, "--benchmark_format=json"] + args.extra
    if args.filter:
        cmd.append(f"--benchmark_filter={args.filter}")
    if args.min_time is not None:
        cmd.append(f"--benchmark_min_time={args.min_time}")
    if args.core is not None and shutil.which("taskset"):
        cmd = ["taskset", "-c", str(args.core)] + cmd
    out = subprocess.run(cmd, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"bench-against: {' '.join(cmd)} exited {out.returncode}: {out.stderr.strip()[:400]}")
    try:
        doc = json.loads(out.stdout)
    except json.JSONDecodeError as e:
        sys.exit(f"bench-against: {program} did not print JSON ({e})")
    figures = {}
    for b in doc.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration":
            continue
        name = b["name"]
        if args.counter:
            if args.counter not in b:
                sys.exit(f"bench-against: {name} of {program} has no counter {args.counter}")
            figures[name] = float(b[args.counter])
        elif "items_per_second" in b:
            figures[name] = float(b["items_per_second"])
        else:
            standard = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
                        "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit",
                        "bytes_per_second", "items_per_second", "label", "error_occurred", "error_message",
                        "aggregate_name", "aggregate_unit"}
            user = [k for k in b if k not in standard]
            figures[name] = float(b[user[0]]) if user else 1.0 / float(b["cpu_time"])
    return figures


def short(x):
    for unit, scale in (("G", 1e9), ("M", 1e6), ("k", 1e3)):
        if abs(x) >= scale:
            return f"{x / scale:.2f} {unit}"
    return f"{x:.2f}"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("old_build")
    p.add_argument("new_build")
    p.add_argument("program", help="bench program name, e.g. bench_grid, or a path relative to the build's bench/")
    p.add_argument("--filter")
    p.add_argument("--rounds", type=int, default=3)
    p.add_argument("--core", type=int, default=0)
    p.add_argument("--min-time", dest="min_time")
    p.add_argument("--counter")
    p.add_argument("extra", nargs="*", help="more arguments for both programs (after --)")
    args = p.parse_args()
    if args.rounds < 1:
        p.error("--rounds must be at least 1")
    programs = []
    for build in (args.old_build, args.new_build):
        path = os.path.join(build, "bench", args.program)
        if not (os.path.isfile(path) and os.access(path, os.X_OK)):
            p.error(f"no benchmark program {path}")
        programs.append(path)
    rounds = {"old": [], "new": []}
    for r in range(args.rounds):
        for side, program in zip(("old", "new"), programs):
            rounds[side].append(run_once(program, args))
            print(f"round {r + 1}/{args.rounds}: {side} done", file=sys.stderr)
    names = [n for n in rounds["new"][0] if n in rounds["old"][0]]
    if not names:
        sys.exit("bench-against: the two programs ran no benchmark of the same name")
    print(f"| benchmark | old ({args.old_build}) | new ({args.new_build}) | ratio of medians |")
    print("|---|---|---|---|")
    for n in names:
        old = [f[n] for f in rounds["old"] if n in f]
        new = [f[n] for f in rounds["new"] if n in f]
        ratio = statistics.median(new) / statistics.median(old)
        print(f"| {n} | {' / '.join(short(x) for x in old)} | {' / '.join(short(x) for x in new)} | {ratio:.2f} x |")


if __name__ == "__main__":
    main()
