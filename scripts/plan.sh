#!/usr/bin/env bash
# Installs dependencies, builds, and runs the main job on the default shipped scenario.
# Extra arguments go to `gantryplan plan`.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
"${BUILD_DIR:-build}/apps/gantryplan" plan "$@"
