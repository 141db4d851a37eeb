#!/usr/bin/env python3
"""The with-North / without-North survey of docs/no-north.md, from `swarmform verify` and
`swarmform global` (both with `--format json`, once without and once with `--no-north`).

usage: scripts/no-north-table.py [BIN] [PATTERN ...]
  (defaults: build/swarmform, every patterns/*.txt)
environment:
  UNIQUE_SECONDS  stop each uniqueness search after this long (default 60)
  GLOBAL_MAX      run `global` for patterns of at most this many robots (default 9)
  GLOBAL_NO_EXPECTED_ABOVE  skip the expected-steps solve (--no-expected) for patterns of
                  more than this many robots (default 9: always solve)
  NO_EXPECTED     comma-separated PATTERN-PRESET names (e.g. triangle9-alt3) to run with
                  --no-expected as well
  JSON_DIR        also write every JSON answer there (one file per run)
  REUSE_JSON      with JSON_DIR: read an answer already there instead of running again
                  (the seconds column then says 0.0)
Prints markdown: the uniqueness table, the rivals drawn, the local proof table, the global
table, and one line per pattern x preset naming the first condition that fails only
without North. Every number in the tables comes from the JSON; nothing is typed by hand.
"""
import glob
import json
import os
import subprocess
import sys
import time

PRESETS = ["baseline", "alt1", "alt2", "alt3", "alt4"]
IDS = ["lemma1", "lemma2.1", "lemma2.2", "theorem.1", "theorem.2", "theorem.3", "theorem.4"]
HEAD = ["L1", "L2(1)", "L2(2)", "T1", "T2", "T3", "T4"]
NAMES = {"lemma1": "Lemma 1", "lemma2.1": "Lemma 2 (1)", "lemma2.2": "Lemma 2 (2)",
         "theorem.1": "condition 1", "theorem.2": "condition 2", "theorem.3": "condition 3",
         "theorem.4": "condition 4"}
# The conditions of the proof in the order the theorem states them (the lemmas first:
# condition 1 is Lemma 1, condition 2 is Lemma 2 or "every active state is simplicial").
ORDER = ["lemma1", "lemma2.1", "lemma2.2", "theorem.3", "theorem.4"]
SHORT = {"holds": "holds", "fails": "FAILS", "not needed": "n/n", "not checked": "n/c"}


def run(binary, args, json_dir, tag):
    if json_dir and os.environ.get("REUSE_JSON"):
        path = os.path.join(json_dir, tag + ".json")
        if os.path.exists(path):
            with open(path) as f:
                return json.load(f), 0.0
    t0 = time.monotonic()
    r = subprocess.run([binary] + args, capture_output=True, text=True)
    seconds = time.monotonic() - t0
    if r.returncode not in (0, 1):
        sys.exit(f"{' '.join(args)}: exit {r.returncode}: {r.stderr}")
    if json_dir:
        with open(os.path.join(json_dir, tag + ".json"), "w") as f:
            f.write(r.stdout)
    return json.loads(r.stdout), seconds


def cell(c):
    text = SHORT[c["verdict"]]
    if c["verdict"] == "fails" and c.get("failing_count") is not None and c["id"] not in ("theorem.1", "theorem.2"):
        text += f" ({c['failing_count']})"
    return text


def unique_text(u):
    if not u["available"]:
        return "n/c"
    others = u["count"] - (1 if u["desired_found"] else 0)
    if not u["complete"]:
        return f"no: {others}+ others (stopped)" if others else "n/c (stopped)"
    if u["unique"]:
        text = "yes"
    elif not u["desired_found"]:
        text = f"no: pattern not static, {u['count']} others"
    else:
        text = f"no: {others} other{'s' if others != 1 else ''}"
    if u.get("up_to_turns"):
        text += f" [{u['count']} class{'es' if u['count'] != 1 else ''}, {u['arrangements_up_to_translation']} fixed]"
    return text


def number(v):
    if v == "infinite":
        return "inf"
    return f"{v:.2f}"


def global_text(g):
    if g is None:
        return "-"
    reach = g["reachability"]
    static = g["static"]
    parts = []
    parts.append("all reach" if reach["all_reach"] else f"{reach['unreachable']} cannot reach")
    if not static["only_desired"]:
        parts.append(f"{static['count']} static")
    if reach["may_fail"] and not reach["all_reach"]:
        parts.append(f"{reach['may_fail']} may fail")
    return ", ".join(parts)


def steps_text(g):
    if g is None or "expected_steps" not in g:
        return "-"
    e = g["expected_steps"]
    return f"{number(e['uniform']['mean'])} / {number(e['growth']['mean'])}"


def seconds_of(g):
    """The analysis's own timings (enumerate, build, reachability, expected steps), in seconds."""
    total = sum(g["seconds"].values())
    if "expected_steps" in g:
        total += g["expected_steps"]["seconds"]
    return total


def nodes_text(g):
    if g is None:
        return "-"
    return str(g["nodes"])


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/swarmform"
    patterns = sys.argv[2:] or sorted(glob.glob("patterns/*.txt"))
    unique_seconds = os.environ.get("UNIQUE_SECONDS", "60")
    global_max = int(os.environ.get("GLOBAL_MAX", "9"))
    no_expected_above = int(os.environ.get("GLOBAL_NO_EXPECTED_ABOVE", "9"))
    json_dir = os.environ.get("JSON_DIR")
    no_expected = set(filter(None, os.environ.get("NO_EXPECTED", "").split(",")))
    if json_dir:
        os.makedirs(json_dir, exist_ok=True)

    rows = []
    for path in patterns:
        name = os.path.splitext(os.path.basename(path))[0]
        for preset in PRESETS:
            row = {"name": name, "preset": preset}
            for north, flag in ((True, []), (False, ["--no-north"])):
                key = "n" if north else "nn"
                tag = f"{name}-{preset}-{'north' if north else 'no-north'}"
                v, sec = run(binary, ["verify", path, "--variant", preset, "--format", "json", "--examples", "4",
                                      "--unique-seconds", unique_seconds, "--global-limit", "0", "-q"] + flag,
                                 json_dir, "verify-" + tag)
                row["verify_" + key] = v
                row["verify_seconds_" + key] = sec
                robots = len(v["pattern"]["cells"]) if "cells" in v["pattern"] else v["pattern"].get("robots")
                row["robots"] = robots
                if robots is not None and robots <= global_max:
                    skip = robots > no_expected_above or f"{name}-{preset}" in no_expected
                    extra = ["--no-expected"] if skip else []
                    g, gsec = run(binary, ["global", path, "--variant", preset, "--format", "json", "--show", "3"]
                                  + extra + flag, json_dir, "global-" + tag)
                    row["global_" + key] = g
                    row["global_seconds_" + key] = gsec
                else:
                    row["global_" + key] = None
            rows.append(row)
            print(f"{name} {preset} done", file=sys.stderr)

    # 1. Uniqueness.
    print("### Uniqueness (`verify`'s search, every robot static)\n")
    print("| pattern | behaviour | with North | without North |")
    print("|---|---|---|---|")
    for r in rows:
        print(f"| {r['name']} | {r['preset']} | {unique_text(r['verify_n']['uniqueness'])} | "
              f"{unique_text(r['verify_nn']['uniqueness'])} |")

    # 2. Rivals that exist only without North, drawn.
    print("\n### Rivals that appear only without North\n")
    any_rival = False
    groups = []  # (pattern, presets, uniqueness without North): presets with the same rivals drawn once
    for r in rows:
        un, unn = r["verify_n"]["uniqueness"], r["verify_nn"]["uniqueness"]
        if not (un["complete"] and un["unique"]) or unn["unique"]:
            continue
        key = (r["name"], unn["count"], unn["complete"], tuple(unn["counter_examples"]))
        if groups and groups[-1][0] == key:
            groups[-1][1].append(r["preset"])
        else:
            groups.append((key, [r["preset"]], unn))
    for (name, _, _, _), presets, unn in groups:
        any_rival = True
        others = unn["count"] - (1 if unn["desired_found"] else 0)
        print(f"**{name} {', '.join(presets)}**: unique with North; without North "
              f"{others} other class{'es' if others != 1 else ''} of all-static arrangements"
              f"{'' if unn['complete'] else ' (search stopped)'}; drawn (some turn of each):\n")
        print("```")
        for i, art in enumerate(unn["counter_examples"]):
            print(f"rival {i + 1}:")
            print(art.rstrip("\n"))
        if len(unn["counter_examples"]) < others:
            print(f"... ({others - len(unn['counter_examples'])} more)")
        print("```\n")
    if not any_rival:
        print("(none)\n")

    # 3. Local proof, both ways.
    print("### Local proof (with North / without North)\n")
    print("A cell reads `with / without`; `*` marks a condition that fails only without North, "
          "followed by the turns that alone already cause it.\n")
    print("| pattern | behaviour | " + " | ".join(HEAD) + " | proven |")
    print("|---|---|" + "---|" * len(HEAD) + "---|")
    for r in rows:
        pn = {c["id"]: c for c in r["verify_n"]["proof"]["conditions"]}
        pnn = {c["id"]: c for c in r["verify_nn"]["proof"]["conditions"]}
        comp = {c["id"]: c for c in r["verify_nn"]["north_comparison"]["conditions"]}
        cells = []
        for i in IDS:
            a, b = cell(pn[i]), cell(pnn[i])
            text = a if a == b else f"{a} / {b}"
            c = comp[i]
            if c["fails_only_without_north"]:
                turns = c["causing_turns_degrees"]
                text += " *" + ("" if not c["turns_checked"] else
                                (" " + ",".join(str(t) for t in turns) if turns else " together"))
            cells.append(text)
        proven = ("yes" if r["verify_n"]["proof"]["proven"] else "no") + " / " + \
                 ("yes" if r["verify_nn"]["proof"]["proven"] else "no")
        print(f"| {r['name']} | {r['preset']} | " + " | ".join(cells) + f" | {proven} |")

    # 4. First condition that fails only without North.
    print("\n### First condition that fails only without North\n")
    print("In the order Lemma 1, Lemma 2 (1), Lemma 2 (2), condition 3, condition 4 (conditions 1 "
          "and 2 are the lemmas again).\n")
    print("| pattern | behaviour | first | all that fail only without North | turns that cause the first | "
          "more failing states without North |")
    print("|---|---|---|---|---|---|")
    tally = {}
    for r in rows:
        comp = {c["id"]: c for c in r["verify_nn"]["north_comparison"]["conditions"]}
        pn = {c["id"]: c for c in r["verify_n"]["proof"]["conditions"]}
        pnn = {c["id"]: c for c in r["verify_nn"]["proof"]["conditions"]}
        worse = []
        for i in ORDER:
            a, b = pn[i].get("failing_count") or 0, pnn[i].get("failing_count") or 0
            if pn[i]["verdict"] == "fails" and pnn[i]["verdict"] == "fails" and b > a:
                worse.append(f"{NAMES[i]} {a} -> {b}")
        only = [i for i in ORDER if comp[i]["fails_only_without_north"]]
        first = only[0] if only else None
        tally[first] = tally.get(first, 0) + 1
        turns = "-"
        if first:
            c = comp[first]
            degrees = c["causing_turns_degrees"]
            turns = ("not tried" if not c["turns_checked"] else
                     (", ".join(f"{d} degrees" for d in degrees) if degrees else "only the turns together"))
        print(f"| {r['name']} | {r['preset']} | {NAMES[first] if first else 'none'} | "
              f"{', '.join(NAMES[i] for i in only) or '-'} | {turns} | {', '.join(worse) or '-'} |")
    print("\nTally of the first condition: " +
          ", ".join(f"{NAMES[k] if k else 'none'} {v}" for k, v in sorted(tally.items(), key=lambda kv: -kv[1])) + "\n")

    # 5. Global analysis.
    print("### Global analysis (`global`, every arrangement of the pattern's size)\n")
    print("Nodes: arrangements up to translation (with North), up to rotation and translation "
          "(without). Expected steps: uniform over starts / growth-process starts; `inf` = some "
          "start may never form it.\n")
    print("| pattern | behaviour | nodes | reach (with) | reach (without) | expected steps with | "
          "expected steps without | seconds with / without (the analysis's own timings) |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        if r["global_n"] is None:
            continue
        print(f"| {r['name']} | {r['preset']} | {nodes_text(r['global_n'])} / {nodes_text(r['global_nn'])} | "
              f"{global_text(r['global_n'])} | {global_text(r['global_nn'])} | {steps_text(r['global_n'])} | "
              f"{steps_text(r['global_nn'])} | {seconds_of(r['global_n']):.1f} / {seconds_of(r['global_nn']):.1f} |")


if __name__ == "__main__":
    main()
