#!/bin/bash
# Every shipped scenario planned three ways with `gantryplan plan` (docs/benchmarks.md "Defaults"):
# the paper's model (plane moves, distance, exact stops, no clearance), the defaults without the
# clearance, and the defaults. One row each: cycle s and planning s (plan.json's stages_s.total).
# Usage: bench/defaults_vs_paper.sh [BUILD_DIR] (default build); a cost cache in a temporary folder.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
gantryplan=${1:-$here/build}/apps/gantryplan
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| scenario | paper's model: cycle s / plan s | defaults, no clearance | defaults (5 mm clearance) | cycle vs paper | clearance's cost |"
echo "|---|---|---|---|---|---|"
for f in "$here"/environments/scenarios/*.json; do
  row=(); cycles=()
  for opts in "--objective distance --moves plane --blend-tolerance 0 --clearance 0" "--clearance 0" ""; do
    # shellcheck disable=SC2086
    "$gantryplan" plan --scenario "$f" --out "$work/out" --cache "$work/cache" $opts > /dev/null 2>&1
    read -r cycle total < <(/usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print('%.2f %.2f' % (d['trajectory']['duration_s'], d['stages_s']['total']))" "$work/out/plan.json")
    row+=("$cycle / $total"); cycles+=("$cycle")
  done
  gain=$(/usr/bin/python3 -c "import sys; p, n, d = map(float, sys.argv[1:]); print('%+.1f %% | %+.2f %%' % (100 * (d / p - 1), 100 * (d / n - 1)))" "${cycles[@]}")
  echo "| $(basename "$f" .json) | ${row[0]} | ${row[1]} | ${row[2]} | $gain |"
done
