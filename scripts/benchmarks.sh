#!/usr/bin/env bash
# Regenerates the blocks of current results in docs/benchmarks.md from their commands: each block
# sits between `<!-- bench NAME -->` and `<!-- /bench NAME -->`; this script runs NAME's command
# (the table below), and writes in its place the command, the build, the date, the machine's load
# and the command's output. The prose around the blocks is not touched (docs/benchmarks.md, top).
# Usage: scripts/benchmarks.sh [--list | --check] [NAME...]   (no NAME: every block;
#        GANTRYPLAN_BUILD_DIR names the build folder, default build/; --check: every block has its
#        markers in the page, once, and the page no others — what the test suite checks)
# A block's command runs from the repository root with $G the CLI, $BUILD the build folder and
# $OUT an empty temporary folder; it prints Markdown. A failed command leaves its block as it was.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${GANTRYPLAN_BUILD_DIR:-build}"
G="$BUILD/apps/gantryplan"
export BUILD G

names=(main-job defaults table2 capacity sizes decode-plans speed costs geometry compare cluttered replan simulate elements dimacs cvrp)
declare -A commands=(
    [main-job]='bench/main_job.sh "$BUILD"'
    [defaults]='bench/defaults_vs_paper.sh "$BUILD"'
    [table2]='"$G" bench table2 --solvers exact,ls,ga,nn,policy,policy-greedy8,policy-multistart,policy-sample --out "$OUT" > /dev/null && cat "$OUT/table2.md"'
    [capacity]='"$G" bench capacity --count 30 --solvers exact --out "$OUT" > /dev/null && cat "$OUT/capacity.md"'
    [sizes]='"$G" bench sizes --sizes 20,50,100,200 --kinds floor,wall,multi --clutter open --count 2 --solvers policy,policy-multistart,auto@2,ls@2 --reference-seconds 10 --reference-runs 1 --exact-seconds 5 --out "$OUT" > /dev/null 2>&1 && cat "$OUT/sizes.md"'
    [decode-plans]='bench/decode_plans.sh "$BUILD"'
    [speed]='bench/policy_speed.sh "$BUILD"'
    [costs]='"$G" bench costs --threads 1 environments/scenarios/{columns,stacks,clamps,mixed,beams}-s123-000.json --out "$OUT" > /dev/null 2>&1 && cat "$OUT/costs.md"'
    [geometry]='echo "\`\`\`"; "$BUILD/bench/gantryplan_geometry_accuracy" 0.05 0 environments/scenarios/*.json 2> /dev/null; echo "\`\`\`"'
    [compare]='"$G" compare --suite beams --count 30 --solvers exact,policy,policy-multistart --cache "" --out "$OUT" > /dev/null 2>&1 && cat "$OUT/compare.md"'
    [cluttered]='"$G" bench cluttered --count 100 --solvers exact,ls,policy,policy-multistart,policy-sample --out "$OUT" > /dev/null 2>&1 && cat "$OUT/cluttered.md"'
    [replan]='bench/replan.sh "$BUILD" 2> /dev/null'
    [simulate]='echo "\`\`\`"; "$G" simulate --jobs 20 --disruptions 2000 --seed 7 --cache "" 2> /dev/null; echo "\`\`\`"'
    [elements]='bench/generated_elements.sh "$BUILD"'
    [dimacs]='"$G" bench files --instances tests/data/benchmarks/sdvrp --reference tests/data/benchmarks/sdvrp/bks.csv --column best_dimacs_value --time-limit 60 --out "$OUT" > /dev/null 2>&1 && cat "$OUT/files.md"'
    [cvrp]='"$G" bench files --instances tests/data/benchmarks/cvrp --reference tests/data/benchmarks/cvrp/optima.csv --column cvrp_opt_nint --time-limit 2 --iterations 100000 --out "$OUT" > /dev/null 2>&1 && cat "$OUT/files.md"'
)
# Roughly how long each takes on the project's 2-core machine, for --list.
declare -A minutes=([main-job]=1 [defaults]=7 [table2]=2 [capacity]=5 [sizes]=6 [decode-plans]=1 [speed]=1 [costs]=1
    [geometry]=2 [compare]=1 [cluttered]=2 [replan]=1 [simulate]=1 [elements]=1 [dimacs]=25 [cvrp]=1)

if [ "${1:-}" = "--list" ]; then
    for n in "${names[@]}"; do printf '%-14s ~%3s min  %s\n' "$n" "${minutes[$n]}" "${commands[$n]}"; done
    exit 0
fi
if [ "${1:-}" = "--check" ]; then
    status=0
    for n in "${names[@]}"; do
        for marker in "<!-- bench $n -->" "<!-- /bench $n -->"; do
            count=$(grep -cxF "$marker" docs/benchmarks.md || true)
            [ "$count" = 1 ] || { echo "docs/benchmarks.md: '$marker' appears $count times, expected once" >&2; status=2; }
        done
    done
    while read -r n; do
        [ -n "${commands[$n]+x}" ] || { echo "docs/benchmarks.md: block '$n' has no command in scripts/benchmarks.sh" >&2; status=2; }
    done < <(sed -n 's/^<!-- bench \(.*\) -->$/\1/p' docs/benchmarks.md)
    exit $status
fi
selected=("$@")
[ ${#selected[@]} -gt 0 ] || selected=("${names[@]}")
for n in "${selected[@]}"; do
    if [ -z "${commands[$n]+x}" ]; then
        echo "scripts/benchmarks.sh: no benchmark block named '$n' (scripts/benchmarks.sh --list)" >&2
        exit 2
    fi
    grep -q "^<!-- bench $n -->\$" docs/benchmarks.md || { echo "docs/benchmarks.md: no block <!-- bench $n -->" >&2; exit 2; }
done
[ -x "$G" ] || { echo "$G: not built (scripts/setup.sh)" >&2; exit 2; }

build=$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!docs' || echo "+changes")
for n in "${selected[@]}"; do
    OUT=$(mktemp -d)
    export OUT
    load=$(cut -d' ' -f1 /proc/loadavg)
    echo "$n: ${commands[$n]}" >&2
    start=$(date +%s)
    if ! output=$(bash -c "${commands[$n]}"); then
        echo "$n: the command failed; its block is left as it was" >&2
        rm -rf "$OUT"
        continue
    fi
    seconds=$(($(date +%s) - start))
    rm -rf "$OUT"
    header="\`scripts/benchmarks.sh $n\` — build $build, $(date -u +%Y-%m-%d), $(nproc) cores, load average $load when it began, ${seconds} s:"
    /usr/bin/python3 - docs/benchmarks.md "$n" "$header" "${commands[$n]}" "$output" <<'PY'
import os, sys
path, name, header, command, output = sys.argv[1:]
text = open(path, encoding="utf-8").read()
begin, end = f"<!-- bench {name} -->\n", f"<!-- /bench {name} -->"
i = text.index(begin) + len(begin)
j = text.index(end, i)
block = f"{header}\n\n    {command}\n\n{output.rstrip()}\n"
tmp = f"{path}.tmp.{os.getpid()}"
with open(tmp, "w", encoding="utf-8") as f:
    f.write(text[:i] + block + text[j:])
os.replace(tmp, path)
PY
    echo "$n: docs/benchmarks.md updated (${seconds} s)" >&2
done
