#!/usr/bin/env bash
# Replanning benchmarks (docs/benchmarks.md "Replanning"): one obstacle dropped mid-tour into a
# plan's path, at several times; the continuation's time and share of pairs replanned; its
# moves (the time objective, the default) against the exact solver's from the same state.
# Usage: bench/replan.sh [BUILD_DIR] [SCENARIO] [TIMES...]   (times default to 1/10 .. 9/10 of
# the plan; EXACT=0: skip the exact comparison); prints Markdown.
set -euo pipefail
build=${1:-build}
scenario=${2:-}
shift 2 2>/dev/null || shift $#
times=("$@")
bin=$(realpath "$build/apps/gantryplan")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
if [ -n "$scenario" ]; then "$bin" plan --scenario "$scenario" --cache cache --out plan-out > plan.txt
else "$bin" plan --cache cache --out plan-out > plan.txt; fi
# By default a tenth, two tenths, ... nine tenths through the plan, whatever its length.
[ ${#times[@]} -gt 0 ] || read -r -a times < <(/usr/bin/python3 -c "import json; d = json.load(open('plan-out/plan.json'))['trajectory']['duration_s']; print(' '.join('%.1f' % (k * d / 10) for k in range(1, 10)))")
echo "The plan: $(grep -o 'execution [0-9.]* s' plan.txt | head -1) ($(grep -o '^scenario [^:]*' plan.txt | head -1))."
echo
echo "| T (s) | continuation written (s) | cached pairs replanned | moves (s) | exact from the state (s) | gap |"
echo "| --- | --- | --- | --- | --- | --- |"
for t in "${times[@]}"; do
    "$bin" state --plan plan-out/plan.json --time "$t" --out s.json > /dev/null
    # A 0.3 m stack set down on the way to a task still owed (between the tool and it), clear of
    # every task's and the storage's column.
    read -r x y < <(/usr/bin/python3 - <<'PY'
import json, math
s = json.load(open('s.json'))
w = json.load(open('plan-out/workcell.json'))
p = s['tool']['position_m']
cols = [t['position_m'] for t in s['tasks']] + [w['storage_m']]
def clear(x, y):
    return all(math.hypot(x - c[0], y - c[1]) > 0.4 for c in cols) and math.hypot(x - p[0], y - p[1]) > 0.4
for t in s['tasks']:
    if t['owed_nails'] <= 0:
        continue
    q = t['position_m']
    for f in (0.5, 0.4, 0.6, 0.3, 0.7):
        x, y = p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])
        if clear(x, y):
            print(f"{x:.3f} {y:.3f}")
            raise SystemExit
print(f"{p[0]:.3f} {p[1] + 0.6:.3f}")
PY
)
    box="box:$(/usr/bin/python3 -c "print(f'{$x-0.15:.3f},{$y-0.15:.3f},0,{$x+0.15:.3f},{$y+0.15:.3f},1.2')"):stack"
    if ! "$bin" replan --plan plan-out/plan.json --state s.json --add-obstacle "$box" --out r > r.txt 2> r.err; then
        echo "| $t | refused: $(tail -1 r.err) | | | | |"
        continue
    fi
    total=$(grep -o 'total [0-9.]* s' r.txt | grep -o '[0-9.]*')
    share=$(grep -o '([0-9.]* % of the cached pairs' r.txt | grep -o '[0-9.]*' | head -1)
    travel=$(grep -o '^moves [0-9.]* s in' r.txt | grep -o '[0-9.]*' | head -1)
    if [ "${EXACT:-1}" = 0 ]; then
        echo "| $t | $total | $share % | $travel | | |"
        continue
    fi
    "$bin" replan --plan plan-out/plan.json --state s.json --add-obstacle "$box" --solver exact --time-limit 60 --out e > e.txt
    exact=$(grep -o '^moves [0-9.]* s in' e.txt | grep -o '[0-9.]*' | head -1)
    status=$(grep -o 'optimal\|feasible' e.txt | head -1)
    # A state with nothing left to move between (the last task reached) has no gap to give.
    gap=$(/usr/bin/python3 -c "t, e = $travel, $exact; print(f'{100 * (t - e) / e:.2f}' if e > 0 else '0.00' if t == e else 'n/a')")
    echo "| $t | $total | $share % | $travel | $exact ($status) | $gap % |"
done
