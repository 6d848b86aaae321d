#!/usr/bin/env bash
# The C++ lines a change touched are formatted as .clang-format says (clang-format 14; column
# limit 130): `scripts/check-format.sh [BASE]` checks the lines changed since BASE (default: the
# last commit's parent), and prints the diff that would fix them. Exit 0 when formatted, 1 when
# not. Untouched lines are left as they are. `git clang-format-14 BASE` formats them in place.
set -euo pipefail
cd "$(dirname "$0")/.."
base=${1:-HEAD~1}
if ! git rev-parse --verify --quiet "$base^{commit}" > /dev/null; then
  echo "check-format: no commit $base to compare with; nothing to check"
  exit 0
fi
out=$(git clang-format-14 --binary clang-format-14 --diff "$base" -- '*.cpp' '*.h' 2>&1) || true
case "$out" in
  *"no modified files to format"*|*"clang-format did not modify any files"*|"") echo "check-format: the lines changed since $base are formatted"; exit 0 ;;
esac
echo "$out"
echo "check-format: the lines above changed since $base are not formatted (fix: git clang-format-14 $base)" >&2
exit 1
