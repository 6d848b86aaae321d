#!/usr/bin/env bash
# Nail lines on generated CAD elements (docs/benchmarks.md "Nail lines"): elements written by
# `gantryplan generate --wup` (seed 7) sequenced by bench/element_sequencing.cpp on the default
# machine over a 32 x 8 m table (the larger frames are longer than 13 m) against the file's
# order, nearest neighbour, long ls runs and a lower bound. Usage: bench/generated_elements.sh
# [BUILD_DIR] [FRAME:TASKS...] (default build; wall:30 wall:60 floor:120 wall:80); prints Markdown.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$here/build}")
shift $(($# > 0 ? 1 : 0))
cells=("$@")
[ ${#cells[@]} -gt 0 ] || cells=(wall:30 wall:60 floor:120 wall:80)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
files=()
for cell in "${cells[@]}"; do
    frame=${cell%:*} tasks=${cell#*:}
    "$build/apps/gantryplan" generate --frame "$frame" --tasks "$tasks" --count 1 --wup --seed 7 --out "$work/$frame-$tasks" > /dev/null
    f=$(ls "$work/$frame-$tasks"/*.wup | head -1)
    mv "$f" "$work/$frame-$tasks.wup"
    files+=("$work/$frame-$tasks.wup")
done
"$build/bench/gantryplan_element_sequencing" --machine "$here/bench/data/long-table-machine.json" --cache "$work/cache" "${files[@]}" 2> /dev/null |
    sed "s#$work/##g"
