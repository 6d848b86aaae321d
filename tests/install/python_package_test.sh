#!/usr/bin/env bash
# The Python package installs offline into a fresh virtual environment (Debian's python3 with its
# numpy, setuptools and pip) with `pip install ./python`, and works from there with no PYTHONPATH:
# its version is the build's and it plans the shipped scenario.
#   python_package_test.sh PYTHON BUILD_DIR SOURCE_DIR
set -euo pipefail
python=$1 build=$2 source=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$python" -m venv --system-site-packages "$work/venv"
GANTRYPLAN_BUILD_DIR="$build" "$work/venv/bin/python" -m pip install --no-build-isolation --no-index --no-cache-dir \
    --disable-pip-version-check -q "$source/python" > "$work/pip.log" 2>&1 || { cat "$work/pip.log"; exit 1; }
cd "$work"
env -u PYTHONPATH "$work/venv/bin/python" - "$work" <<'PY'
import sys
import gantryplan as gp
assert gp.__file__.startswith(sys.argv[1] + "/venv/"), gp.__file__
plan = gp.plan(gp.read_workcell(str(gp.default_scenario())), costs="oracle", solver="nn")
assert plan.valid
print("installed package", gp.__version__, "planned", plan.workcell.name)
PY
version=$("$work/venv/bin/python" -c 'import gantryplan; print(gantryplan.__version__)')
"$work/venv/bin/python" -m pip show gantryplan > "$work/show.txt"
grep "^Version: $version\$" "$work/show.txt" > /dev/null || { cat "$work/show.txt"; exit 1; }
