#!/usr/bin/env bash
# The run command of README.md: install what is missing, build, run the default study (the
# paper's cases and a coarse speed sweep) and the coarse flutter map, and write their
# figures as PNG into OUT/figures (OUT = out/default unless given).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${BUILD_DIR:-build}
out=${1:-out/default}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j "$(nproc)" --target wakesweep_cli
"$build/wakesweep" run configs/default_study.yaml -o "$out" -j "$(nproc)"
"$build/wakesweep" run configs/flutter_map.yaml -o "$out/flutter_map" -j "$(nproc)"
# (from the repository root `python3 -m wakesweep` needs no PYTHONPATH: ./wakesweep is a shim)
# The flutter map first, so that the report's index.html shows it with the rest.
/usr/bin/python3 -m wakesweep plot flutter "$out/flutter_map" -o "$out/figures/flutter_map.png"
/usr/bin/python3 -m wakesweep report "$out"
echo "figures: $out/figures/ (open $out/figures/index.html)"
