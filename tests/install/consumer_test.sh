#!/usr/bin/env bash
# Installs the build under a fresh prefix, builds examples/consumer against the installed package
# (find_package(gantryplan)), moves the prefix so no build or source path can be what it finds,
# and runs both the consumer and the installed CLI there (the CLI needs no help: its RPATH is
# relative).
#   consumer_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
test -f "$work/prefix/share/gantryplan/models/paper-q100.pt"
test -f "$work/prefix/share/gantryplan/scenarios/beams-s123-000.json"
test -f "$work/prefix/include/gantryplan/pipeline/Plan.h"
cmake -S "$source/examples/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log"
cmake --build "$work/consumer" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
if grep -rqaF "$(cd "$source" && pwd)" "$work/prefix/bin" "$work/prefix/lib"; then
    echo "an installed binary holds the source path $(cd "$source" && pwd)"; exit 1
fi
if grep -rqaF "$(cd "$build" && pwd)" "$work/prefix/bin" "$work/prefix/lib"; then
    echo "an installed binary holds the build path $(cd "$build" && pwd)"; exit 1
fi
mv "$work/prefix" "$work/moved"
cd "$work"
# The consumer's RPATH names the old prefix: point the loader at the moved libraries.
libdir=$(cd "$work/moved" && dirname "$(find . -name libgantryplan_pipeline.so | head -1)")
env -u GANTRYPLAN_DATA_DIR -u GANTRYPLAN_POLICY LD_DEBUG=files LD_LIBRARY_PATH="$work/moved/$libdir" "$work/consumer/plan_workcell" > consumer.txt 2> loader.txt
grep -q "beams-s123-000: 2 tours" consumer.txt || { cat consumer.txt; exit 1; }
# auto proves this plan with exact: no policy decodes, so the consumer never loads torch.
if grep -q libtorch loader.txt; then echo "the consumer loaded libtorch though no policy decoded"; exit 1; fi
grep -q "collision-free" consumer.txt
test -s consumer-out/plan.json
env -u GANTRYPLAN_DATA_DIR -u GANTRYPLAN_POLICY "$work/moved/bin/gantryplan" plan --costs oracle --cache '' --out cli-out > cli.txt
grep -q "scenario beams-s123-000" cli.txt || { cat cli.txt; exit 1; }
test -s cli-out/plan.json
# A policy decode from the moved prefix: the policy library is found beside the others and loaded.
env -u GANTRYPLAN_DATA_DIR -u GANTRYPLAN_POLICY "$work/moved/bin/gantryplan" solve --solver policy \
    --instance "$source/tests/data/benchmarks/sdvrp/SET-4/eil22.sd" > policy.txt
grep -q "tour 1" policy.txt || { cat policy.txt; exit 1; }
echo "installed package: consumer and CLI planned the shipped scenario from a moved prefix"
