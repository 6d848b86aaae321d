#!/usr/bin/env bash
# Training throughput with 1 and 2 ranks on this machine, one thread each, in one run
# (docs/experiments/results-history.md "Distributed training"). Same global batch: 1 rank x B, 2 ranks x B/2.
# Usage: bench/distributed_throughput.sh [BUILD_DIR] [STEPS] [GLOBAL_BATCH]
set -euo pipefail
build=${1:-build}
steps=${2:-20}
batch=${3:-64}
bin=$build/apps/gantryplan
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
common="--distribution paper --baseline pomo --reference none --validation 8 --eval-every $steps --threads 1 --steps $steps --checkpoint-minutes 1000"
rate() { grep -o '[0-9.]* inst/s' "$1" | tail -1; }
timing() { grep -o 'per step .*' "$1" | tail -1; }
"$bin" train $common --batch "$batch" --out "$work/one" 2> "$work/one.err" > /dev/null
echo "1 rank  x batch $batch: $(rate "$work/one.err")"
"$bin" train $common --batch $((batch / 2)) --world-size 2 --rank 0 --master 127.0.0.1:0 --out "$work/two" \
    2> "$work/two0.err" > /dev/null &
zero=$!
port=""
for _ in $(seq 1 100); do
    port=$(grep -o 'rendezvous at [^ ,]*' "$work/two0.err" 2>/dev/null | grep -o '[0-9]*$' || true)
    [ -n "$port" ] && break
    sleep 0.1
done
[ -n "$port" ] || { echo "rank 0 did not report its port" >&2; cat "$work/two0.err" >&2; exit 1; }
"$bin" train $common --batch $((batch / 2)) --world-size 2 --rank 1 --master 127.0.0.1:"$port" --out "$work/two1" \
    2> "$work/two1.err" > /dev/null
wait "$zero"
echo "2 ranks x batch $((batch / 2)): $(rate "$work/two0.err")  ($(timing "$work/two0.err"))"
