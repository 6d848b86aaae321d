#!/usr/bin/env bash
# Inspects every .wup file in a folder with the built CLI and prints one row per file: nail lines,
# nails, nails to set, warnings, or the error (docs/elements.md "Real exports").
#   bench/inspect_elements.sh FOLDER [--machine M]
set -uo pipefail
folder=${1:?usage: bench/inspect_elements.sh FOLDER [--machine M]}
shift
bin="$(dirname "$0")/../build/apps/gantryplan"
printf '| file | nail lines | nails in lines | nails to set | warnings | result |\n| --- | --- | --- | --- | --- | --- |\n'
read_ok=0 total=0
for f in "$folder"/*.wup; do
  total=$((total + 1))
  out=$("$bin" inspect "$f" --out '' "$@" 2>&1)
  rc=$?
  name=$(basename "$f")
  if [[ $rc -eq 0 ]]; then
    read_ok=$((read_ok + 1))
    t=$(grep '^total:' <<<"$out" | sed -E 's/total: ([0-9]+) nail lines, ([0-9]+) nails in lines, ([0-9]+) nails to set.*/\1 | \2 | \3/')
    printf '| %s | %s | %s | read |\n' "$name" "$t" "$(grep -c '^warning:' <<<"$out")"
  else
    printf '| %s | | | | | exit %s: %s |\n' "$name" "$rc" "$(tail -1 <<<"$out" | sed "s|$folder/||")"
  fi
done
echo
echo "$read_ok of $total files read"
