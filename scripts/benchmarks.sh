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

names=(defaults table2 capacity decode-plans)
declare -A commands=(
    [defaults]='bench/defaults_vs_paper.sh "$BUILD"'
    [table2]='"$G" bench table2 --solvers exact,ls,ga,nn,policy,policy-greedy8,policy-multistart,policy-sample --out "$OUT" > /dev/null && cat "$OUT/table2.md"'
    [capacity]='"$G" bench capacity --count 30 --solvers exact --out "$OUT" > /dev/null && cat "$OUT/capacity.md"'
    [decode-plans]='bench/decode_plans.sh "$BUILD"'
)
# Roughly how long each takes on the project's 2-core machine, for --list.
declare -A minutes=([defaults]=8 [table2]=4 [capacity]=5 [decode-plans]=1)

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
