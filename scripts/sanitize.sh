#!/usr/bin/env bash
# AddressSanitizer + UndefinedBehaviorSanitizer run of the fast tests and the reader fuzzer
# (docs/robustness.md). Configures its own build folder (build-asan/, or $ASAN_BUILD_DIR) with
# -DGANTRYPLAN_SANITIZE=ON, builds only the two test programs that need no torch at test time
# (gantryplan_tests, gantryplan_lowlevel_tests; the policy tests are left out: libtorch itself is
# not instrumented and its allocator and thread pools are not meant to run under ASan) and the
# Python module, and runs
#   ctest -L fast                (the model, solvers and core; the fast tests of those two programs)
#   ctest -R 'Fuzz|Hostile'      (the reader fuzzer, the hostile-input corpus and checks)
#   pytest python/tests          (the bindings' tests and hostile cases, the interpreter preloading
#                                the sanitizers' runtimes: Python itself is not instrumented; a
#                                policy decode loads the instrumented policy library and torch)
# Any sanitizer report aborts the test that caused it, so a green run means no report.
# Usage: scripts/sanitize.sh [-jN]   (default -j2; GANTRYPLAN_FUZZ_MUTANTS raises the fuzzer's count)
set -euo pipefail
cd "$(dirname "$0")/.."
JOBS="${1:--j2}"
BUILD="${ASAN_BUILD_DIR:-build-asan}"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DGANTRYPLAN_SANITIZE=ON -DGANTRYPLAN_BUILD_BENCH=OFF >/dev/null
cmake --build "$BUILD" "$JOBS" --target gantryplan_tests gantryplan_lowlevel_tests _gantryplan
export ASAN_OPTIONS="${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
# Leaks inside the uninstrumented third-party libraries (torch, OMPL, OctoMap singletons) are not ours.
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp}"
# ASan and UBSan slow the code several-fold: a fuzz mutant counts as hanging after 60 s, not 5.
export GANTRYPLAN_FUZZ_SLOW_SECONDS="${GANTRYPLAN_FUZZ_SLOW_SECONDS:-60}"
cd "$BUILD"
# Only the programs built above: the placeholders CMake registers for the others ("*_NOT_BUILT").
ctest -L fast -E "_NOT_BUILT" --output-on-failure "$JOBS" --timeout 900
ctest -R "Fuzz|Hostile" -E "_NOT_BUILT" --output-on-failure "$JOBS" --timeout 900
# The interpreter is not instrumented: the runtimes must be loaded before anything else, and the
# interpreter's own allocations that live until exit are not leaks of ours (leak checking off).
ASAN_OPTIONS="${ASAN_OPTIONS}:detect_leaks=0" \
  LD_PRELOAD="$(gcc -print-file-name=libasan.so):$(gcc -print-file-name=libubsan.so)" \
  PYTHONPATH="$PWD/python" /usr/bin/python3 -m pytest -q -p no:cacheprovider ../python/tests
