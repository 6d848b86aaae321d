#!/usr/bin/env bash
# The decode plans of the shipped policy solvers on frames of 18-200 tasks (docs/policy.md "The
# decode plan"): per frame and solver the readings `solve --explain` lists, the plan's estimate
# and the decode's wall time on this machine (`solve`, two decode threads), the estimate's margin.
# Usage: bench/decode_plans.sh [BUILD_DIR] (default build); validation seed 7, one frame a size.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
gantryplan=${1:-$here/build}/apps/gantryplan
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$gantryplan" generate --seed 7 --count 1 --out "$work/paper-18" > /dev/null
for cell in floor-40 wall-100 floor-100 multi-150 wall-200; do
    "$gantryplan" generate --frame "${cell%-*}" --tasks "${cell#*-}" --seed 7 --count 1 --out "$work/$cell" > /dev/null
done
echo "| frame | solver | readings | estimate (s) | decode (s) | estimate / decode |"
echo "|---|---|---|---|---|---|"
for cell in paper-18 floor-40 wall-100 floor-100 multi-150 wall-200; do
    f=$(ls "$work/$cell"/*.json | head -1)
    for solver in policy policy-greedy8 policy-multistart; do
        plan=$("$gantryplan" solve --solver "$solver" --instance "$f" --explain)
        tasks=$(head -1 <<< "$plan" | sed 's/.*(\([0-9]*\) tasks.*/\1/')
        estimate=$(head -1 <<< "$plan" | sed 's/.*about \([0-9.e+-]*\) s.*/\1/')
        readings=$(grep -c '^  \(the whole\|cut\|strip\)' <<< "$plan")
        decode=$("$gantryplan" solve --solver "$solver" --instance "$f" --quiet | sed 's/.*tours, \([0-9.]*\) s.*/\1/')
        ratio=$(/usr/bin/python3 -c "import sys; print('%.1f' % (float(sys.argv[1]) / max(float(sys.argv[2]), 1e-3)))" "$estimate" "$decode")
        echo "| ${cell%-*} $tasks tasks | $solver | $readings | $(printf %.3f "$estimate") | $decode | $ratio |"
    done
done
