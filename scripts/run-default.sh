#!/usr/bin/env bash
# The run command of README.md: install what is missing, build, run the default study (the
# paper's cases and a coarse speed sweep) and write its standard figures as PNG.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
out=${1:-out/default}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target wakesweep_cli
"$build/wakesweep" run configs/default_study.yaml -o "$out" -j "$(nproc)"
PYTHONPATH="$PWD/postprocess${PYTHONPATH:+:$PYTHONPATH}" /usr/bin/python3 -m wakesweep report "$out"
echo "figures: $out/figures/"
