#!/usr/bin/env python3
"""The pattern x behaviour x condition table of docs/proof.md, from `swarmform verify --format json`.

usage: scripts/proof-table.py [BIN] [PATTERN ...]   (defaults: build/swarmform, every patterns/*.txt)
Each uniqueness search is stopped after UNIQUE_SECONDS (environment, default 60).
"""
import glob
import json
import os
import subprocess
import sys

PRESETS = ["baseline", "alt1", "alt2", "alt3", "alt4"]
IDS = ["lemma1", "lemma2.1", "lemma2.2", "theorem.1", "theorem.2", "theorem.3", "theorem.4"]
SHORT = {"holds": "holds", "fails": "FAILS", "not needed": "n/n", "not checked": "n/c"}


def main():
    binary = sys.argv[1] if len(sys.argv) > 1 else "build/swarmform"
    patterns = sys.argv[2:] or sorted(glob.glob("patterns/*.txt"))
    print("| pattern | behaviour | L1 | L2(1) | L2(2) | T1 | T2 | T3 | T4 | proven | unique | verify |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for path in patterns:
        name = os.path.splitext(os.path.basename(path))[0]
        for preset in PRESETS:
            run = subprocess.run([binary, "verify", path, "--variant", preset, "--format", "json",
                                  "--unique-seconds", os.environ.get("UNIQUE_SECONDS", "60"),
                                  "--global-limit", "0", "--quiet"],
                                 capture_output=True, text=True)
            if run.returncode not in (0, 1):
                sys.exit(f"{path} {preset}: exit {run.returncode}: {run.stderr}")
            j = json.loads(run.stdout)
            verdicts = {c["id"]: c for c in j["proof"]["conditions"]}
            cells = []
            for i in IDS:
                c = verdicts[i]
                text = SHORT[c["verdict"]]
                if c["verdict"] == "fails" and c.get("failing_count") is not None and not i.startswith("theorem.1") \
                        and i != "theorem.2":
                    text += f" ({c['failing_count']})"
                cells.append(text)
            u = j["uniqueness"]
            if not u["available"]:
                unique = "n/c"
            elif not u["complete"]:
                others = u["count"] - (1 if u["desired_found"] else 0)
                unique = f"no: {others}+ others (search stopped)" if others else "n/c (search stopped)"
            elif u["unique"]:
                unique = "yes"
            else:
                unique = f"no: {u['outcome']} ({u['count']})"
            print(f"| {name} | {preset} | " + " | ".join(cells) +
                  f" | {'yes' if j['proof']['proven'] else 'no'} | {unique} | {run.returncode} |")


if __name__ == "__main__":
    main()
