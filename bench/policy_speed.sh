#!/usr/bin/env bash
# The shipped solvers' speed (docs/benchmarks.md "Speed"): Google Benchmark cases of
# bench/solvers_benchmark.cpp, medians of 3 repetitions, as a Markdown table with what each case
# decodes. Usage: bench/policy_speed.sh [BUILD_DIR] (default build).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$(realpath "${1:-$here/build}")
cd "$here"
export GANTRYPLAN_POLICY=${GANTRYPLAN_POLICY:-$here/models/paper-q100.pt}
filter='^(runSolver/.*|policyGreedy100|policyGreedy200|policyGreedyRegions/1/1/real_time|policyGreedyRegions/1/2/real_time|policyGreedyThroughput/1/0/1/real_time|policyGreedyThroughput/1/1/2/real_time)$'
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$build/bench/gantryplan_benchmarks" --benchmark_filter="$filter" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=json > "$work/runs.json" 2> /dev/null
/usr/bin/python3 - "$work/runs.json" <<'PY'
import json, sys
what = {
    "runSolver/nn": "nn, one paper frame (18 tasks)",
    "runSolver/ga": "ga, one paper frame",
    "runSolver/ls": "ls, one paper frame",
    "runSolver/exact/iterations:3": "exact, one paper frame (proves it)",
    "runSolver/policy_greedy/real_time": "policy (shipped decode), one paper frame",
    "runSolver/policy_greedy8/real_time": "policy-greedy8, one paper frame",
    "runSolver/policy_multistart/real_time": "policy-multistart, one paper frame",
    "runSolver/policy_sample/real_time": "policy-sample, one paper frame",
    "policyGreedy100": "the model alone, greedy, a 98-task cassette whole, one thread",
    "policyGreedy200": "the model alone, greedy, a 194-task cassette whole, one thread",
    "policyGreedyRegions/1/1/real_time": "policy (shipped decode), the 98-task cassette, one thread",
    "policyGreedyRegions/1/2/real_time": "policy (shipped decode), the 98-task cassette, two threads",
    "policyGreedyThroughput/1/0/1/real_time": "256 paper frames as one batch, the model whole, one thread",
    "policyGreedyThroughput/1/1/2/real_time": "256 paper frames as one batch, policy (shipped decode), two threads",
}
unit = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
print("| case | what | time (ms) | frames/s |")
print("| --- | --- | --- | --- |")
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("aggregate_name") != "median":
        continue
    name, rate = b["run_name"], b.get("items_per_second")
    ms = b["real_time"] * unit[b["time_unit"]]
    print(f"| `{name}` | {what.get(name, name)} | {ms:.2f} | {'%.0f' % rate if rate else ''} |")
PY
