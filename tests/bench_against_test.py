#!/usr/bin/env python3
"""scripts/bench-against.py on two fake benchmark programs with known figures: the table's
figures and ratio, a user counter, and the refusals (missing program: exit 2; a program that
fails or prints no JSON: exit 1, naming it)."""
import os, subprocess, sys, tempfile

script = sys.argv[1]
tmp = tempfile.mkdtemp(prefix="swarmform-bench-against-")


def fake(build, items, counter, code=0, text=None):
    os.makedirs(os.path.join(tmp, build, "bench"), exist_ok=True)
    path = os.path.join(tmp, build, "bench", "bench_fake")
    body = text if text is not None else (
        '{"benchmarks": [{"name": "BM_A", "run_type": "iteration", "cpu_time": 1, "items_per_second": %s},'
        ' {"name": "BM_B", "run_type": "iteration", "cpu_time": 1, "sim_s_per_wall_s": %s},'
        ' {"name": "BM_A_mean", "run_type": "aggregate", "items_per_second": 1}]}' % (items, counter))
    with open(path, "w") as f:
        f.write("#!/bin/sh\ncat <<'JSON'\n%s\nJSON\nexit %d\n" % (body, code))
    os.chmod(path, 0o755)
    return os.path.join(tmp, build)


def run(*args):
    return subprocess.run([sys.executable, script, *args], capture_output=True, text=True)


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)


old, new = fake("old", 2e6, 50.0), fake("new", 5e6, 125.0)
r = run(old, new, "bench_fake", "--rounds", "2")
check(r.returncode == 0, f"plain run exits 0 (got {r.returncode}: {r.stderr})")
check("| BM_A | 2.00 M / 2.00 M | 5.00 M / 5.00 M | 2.50 x |" in r.stdout, "items_per_second row:\n" + r.stdout)
check("| BM_B | 50.00 / 50.00 | 125.00 / 125.00 | 2.50 x |" in r.stdout, "user counter row:\n" + r.stdout)
check("BM_A_mean" not in r.stdout, "aggregates are left out")
r = run(old, new, "bench_fake", "--rounds", "1", "--counter", "sim_s_per_wall_s")
check(r.returncode == 1 and "has no counter sim_s_per_wall_s" in r.stderr, "a named counter a benchmark lacks: exit 1")
r = run(old, new, "bench_nothing")
check(r.returncode == 2 and "no benchmark program" in r.stderr, "missing program: exit 2")
r = run(old, new, "bench_fake", "--rounds", "0")
check(r.returncode == 2, "--rounds 0: exit 2")
broken = fake("broken", 1, 1, code=3)
r = run(broken, new, "bench_fake", "--rounds", "1")
check(r.returncode == 1 and "exited 3" in r.stderr, "a failing program: exit 1 naming it")
garbled = fake("garbled", 1, 1, text="not json")
r = run(garbled, new, "bench_fake", "--rounds", "1")
check(r.returncode == 1 and "did not print JSON" in r.stderr, "no JSON: exit 1")

subprocess.run(["rm", "-rf", tmp])
if failures:
    print("FAILED:\n" + "\n".join(failures))
    sys.exit(1)
print("bench-against: all checks passed")
