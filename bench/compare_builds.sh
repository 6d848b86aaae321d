#!/usr/bin/env bash
# One solver of two builds on the same generated frames, each with the same time limit per
# instance: the per-cell mean of new/old - 1 (negative: the new build's plans are shorter).
# Both builds run at once, one per core, so they share the machine's load alike.
# Usage: bench/compare_builds.sh OLD_BUILD NEW_BUILD [SOLVER] [SECONDS] [SEED] [COUNT] [SIZES] [KINDS]
#   defaults: ls, 1 s, validation seed 7, 4 instances, sizes 100,200, kinds floor,wall,multi
# A build folder holds apps/gantryplan and lib/ (a build tree, or a copy of its binary and libraries).
set -euo pipefail
old=$(realpath "$1") new=$(realpath "$2")
solver=${3:-ls} seconds=${4:-1} seed=${5:-7} count=${6:-4} sizes=${7:-100,200} kinds=${8:-floor,wall,multi}
run() { LD_LIBRARY_PATH="$1/lib" "$1/apps/gantryplan" "${@:2}"; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for kind in ${kinds//,/ }; do
    for size in ${sizes//,/ }; do
        run "$new" generate --frame "$kind" --tasks "$size" --count "$count" --seed "$seed" --out "$work/inst/$kind-$size" > /dev/null
    done
done
solveAll() {  # build, output file
    for cell in "$work"/inst/*; do
        run "$1" solve --solver "$solver" --instance "$cell" --time-limit "$seconds" --quiet |
            grep -v '^mean' | sed "s|^|$(basename "$cell") |"
    done > "$2"
}
solveAll "$old" "$work/old.txt" &
solveAll "$new" "$work/new.txt"
wait
python3 - "$work/old.txt" "$work/new.txt" <<'PY'
import collections, sys
def costs(path):  # "cell instance: distance 74.53 m, ..."
    return {tuple(line.split()[:2]): float(line.split()[3]) for line in open(path)}
old, new = costs(sys.argv[1]), costs(sys.argv[2])
cells = collections.defaultdict(list)
for key, cost in old.items():
    cells[key[0]].append(new[key] / cost - 1)
every = []
print("| cell | new/old - 1 (mean) | better | worse |\n| --- | --- | --- | --- |")
for cell in sorted(cells):
    v = cells[cell]
    every += v
    print(f"| {cell} | {100 * sum(v) / len(v):+.2f} % | {sum(x < -1e-9 for x in v)} | {sum(x > 1e-9 for x in v)} |")
print(f"| all | {100 * sum(every) / len(every):+.2f} % | {sum(x < -1e-9 for x in every)} | {sum(x > 1e-9 for x in every)} |")
PY
