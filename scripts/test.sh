#!/usr/bin/env bash
# The test command of README.md: install what is missing, build with warnings as errors,
# run the whole suite (ctest: unit, validation, engine, mpi; pytest: postprocess/tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DWAKESWEEP_WERROR=ON
cmake --build "$build" -j "$(nproc)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
ctest --test-dir "$build" --output-on-failure -j "$(nproc)"
if [ -d postprocess/tests ]; then
  WAKESWEEP_CLI="$PWD/$build/wakesweep" /usr/bin/python3 -m pytest -q postprocess/tests
fi
