#!/usr/bin/env python3
"""The speed table of docs/no-north.md "Speed": `unique` with North and with --no-north,
alternating, one thread, under `nice -n 10`; CPU seconds (user + system) of each process.

usage: python3 scripts/no-north-speed.py build/swarmform [ROUNDS] [METHOD]

METHOD is `unique --method`'s: search (the default here), rows or auto.
"""
import json, os, statistics, subprocess, sys, tempfile

B = sys.argv[1]
rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
method = sys.argv[3] if len(sys.argv) > 3 else "search"
tmp = tempfile.mkdtemp()


def static_set(pattern, variant):
    """The static states (desired and blocked) of a pattern's rules without North, as a file."""
    j = json.loads(subprocess.run([B, "rules", pattern, "--variant", variant, "--no-north", "--format", "json"],
                                  capture_output=True, text=True, check=True).stdout)
    ids = sorted({x if isinstance(x, int) else x["id"] for x in j["desired"] + j["blocked"]})
    path = os.path.join(tmp, f"{pattern}-{variant}.txt")
    with open(path, "w") as f:
        f.write(",".join(map(str, ids)) + "\n")
    return path


t16a3 = static_set("triangle16", "alt3")
t25a2 = static_set("triangle25", "alt2")
cases = ["triangle9", "triangle16 --variant alt3", "triangle16 --variant alt4", "triangle25 --variant alt2",
         "t12 --variant alt4", f"--static-states {t16a3} -n 16", f"--static-states {t25a2} -n 25", "--all-static -n 9"]
if method != "search":  # the larger counts that only the rows finish in seconds
    cases += ["--all-static -n 10", "--all-static -n 11"]
names = {t16a3: "T16A3", t25a2: "T25A2"}
res, loads = {}, []
for rnd in range(rounds):
    for c in cases:
        for nn in ["", "--no-north"]:
            cmd = f"nice -n 10 /usr/bin/time -f 'CPU %U %S' {B} unique {c} {nn} --method {method} -q --format json --max-listed 1 --threads 1"
            p = subprocess.run(cmd, shell=True, capture_output=True, text=True)
            j = json.loads(p.stdout)
            cpu = [l for l in p.stderr.splitlines() if l.startswith("CPU ")][-1].split()
            s = j["search"]
            work = f"{s['row_states']:,} row states" if s.get("method") == "rows" else f"{s['nodes']:,} nodes"
            res.setdefault((c, nn), []).append((float(cpu[1]) + float(cpu[2]), work, s.get("method", "-"),
                                                j["count"], j.get("arrangements_up_to_translation")))
            loads.append(float(open("/proc/loadavg").read().split()[0]))
            print(rnd, c, nn, res[(c, nn)][-1], loads[-1], file=sys.stderr, flush=True)
print("load average", min(loads), "to", max(loads))
for c in cases:
    a, b = res[(c, "")], res[(c, "--no-north")]
    ta, tb = statistics.median(x[0] for x in a), statistics.median(x[0] for x in b)
    shown = c
    for path, name in names.items():
        shown = shown.replace(path, name)
    print(f"| `$B unique {shown}` | {a[0][3]:,} arrangements, {a[0][1]}, {a[0][2]}, {ta:.3g} s "
          f"({' / '.join('%.3g' % x[0] for x in a)}) | {b[0][3]:,} classes ({b[0][4]:,} arrangements), "
          f"{b[0][1]}, {b[0][2]}, {tb:.3g} s ({' / '.join('%.3g' % x[0] for x in b)}) |")
