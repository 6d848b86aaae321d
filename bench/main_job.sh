#!/usr/bin/env bash
# The main job (docs/benchmarks.md "The main job"): `gantryplan plan` with no arguments, cold
# (an empty folder: no path-cost cache), its wall time and peak memory, what it planned.
# Usage: bench/main_job.sh [BUILD_DIR] (default build); prints Markdown.
set -euo pipefail
bin=$(realpath "${1:-build}/apps/gantryplan")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
/usr/bin/time -f "%e %M" -o time.txt "$bin" plan > plan.txt 2> /dev/null
read -r wall kilobytes < time.txt
/usr/bin/python3 - "$wall" "$kilobytes" <<'PY'
import json, sys
wall, kilobytes = float(sys.argv[1]), int(sys.argv[2])
p = json.load(open("plan-out/plan.json"))
t, s = p["trajectory"], p["stages_s"]
segments = ", ".join(f"{k} {v:.2f}" for k, v in t["seconds_by_segment"].items())
stages = ", ".join(f"{k.replace('_', ' ')} {v:.3f}" for k, v in s.items() if k != "total")
lines = open("plan.txt").read().splitlines()
print("| what | measured |")
print("| --- | --- |")
print(f"| scenario | {p['scenario'].get('name', '')} ({len(p['instance']['tasks'])} tasks) |")
print(f"| sequence | {p['solver_label']}, {t['travel_m']:.2f} m of travel |")
print(f"| cycle | **{t['duration_s']:.2f} s** ({segments} s) |")
print(f"| stages, s | {stages}; total {s['total']:.3f} |")
print(f"| the process | **{wall:.2f} s wall**, {kilobytes / 1024:.0f} MB peak |")
print(f"| re-validation | {next((l.split(': ', 1)[1] for l in lines if l.startswith('re-validated')), '')} |")
PY
