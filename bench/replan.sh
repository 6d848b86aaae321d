#!/usr/bin/env bash
# Replanning benchmarks (docs/benchmarks.md "Replanning"): one obstacle dropped mid-tour into a
# plan's path, at several times; the continuation's time and share of pairs replanned; its
# travel against the exact solver's from the same state.
# Usage: bench/replan.sh [BUILD_DIR] [SCENARIO] [TIMES...]
set -euo pipefail
build=${1:-build}
scenario=${2:-}
shift 2 2>/dev/null || shift $#
times=("$@")
[ ${#times[@]} -gt 0 ] || times=(15 30 45 60 75 90 105 120 135 150)
bin=$(realpath "$build/apps/gantryplan")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
if [ -n "$scenario" ]; then "$bin" plan --scenario "$scenario" --cache cache --out plan-out > plan.txt
else "$bin" plan --cache cache --out plan-out > plan.txt; fi
echo "plan: $(grep -c . plan.txt) lines, $(grep -o 'execution [0-9.]* s' plan.txt | head -1)"
printf "%8s %10s %10s %10s %10s %10s\n" time_s replan_s share_% travel_m exact_m gap_%
for t in "${times[@]}"; do
    "$bin" state --plan plan-out/plan.json --time "$t" --out s.json > /dev/null
    # A 0.3 m stack set down on the path the tool takes next: at the midpoint of the move under way
    # when it moves, else beside the tool's position.
    read -r x y < <(python3 - <<'PY'
import json
s = json.load(open('s.json'))
p = s['tool']['position_m']
print(p[0] + 0.6, p[1])
PY
)
    box="box:$(python3 -c "print(f'{$x-0.15:.3f},{$y-0.15:.3f},0,{$x+0.15:.3f},{$y+0.15:.3f},1.2')"):stack"
    if ! "$bin" replan --plan plan-out/plan.json --state s.json --add-obstacle "$box" --out r > r.txt 2> r.err; then
        printf "%8s  refused: %s\n" "$t" "$(tail -1 r.err)"
        continue
    fi
    total=$(grep -o 'total [0-9.]* s' r.txt | grep -o '[0-9.]*')
    share=$(grep -o '([0-9.]* % of the cached pairs' r.txt | grep -o '[0-9.]*' | head -1)
    travel=$(grep -o '^travel [0-9.]* m' r.txt | grep -o '[0-9.]*')
    "$bin" replan --plan plan-out/plan.json --state s.json --add-obstacle "$box" --solver exact --time-limit 60 --out e > e.txt
    exact=$(grep -o '^travel [0-9.]* m' e.txt | grep -o '[0-9.]*')
    status=$(grep -o 'optimal\|feasible' e.txt | head -1)
    gap=$(python3 -c "print(f'{100*($travel-$exact)/$exact:.2f}')")
    printf "%8s %10s %10s %10s %10s %10s %s\n" "$t" "$total" "$share" "$travel" "$exact" "$gap" "(exact: $status)"
done
