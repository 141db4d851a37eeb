#!/usr/bin/env bash
# The main job behind `make run`: every analysis swarmform has, on one pattern, with the
# results written under OUT. Later parts of the tool add their step here.
set -euo pipefail
bin=${1:-build/swarmform}
pattern=${2:-patterns/triangle9.txt}
out=${3:-out}
mkdir -p "$out"

echo "== swarmform rules $pattern"
"$bin" rules "$pattern" --table-limit 20 | tee "$out/rules.txt"
"$bin" rules "$pattern" --format json > "$out/rules.json"
"$bin" rules "$pattern" --format swarmulator > "$out/rules-swarmulator.txt"
echo
echo "main job done: results in $out/"
