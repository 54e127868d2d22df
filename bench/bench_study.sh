#!/usr/bin/env bash
# Study-engine throughput: one sweep of 200 short cases (the paper's section, 100 speeds x 2
# mass ratios, 100 steps each) run
#   1. wakesweep run -j 1          4. GNU parallel -j 2 running `wakesweep case` once per case
#   2. wakesweep run -j 2             (the same 200 case files, from `wakesweep plan --write-cases`)
#   3. mpirun -np 2 wakesweep run -j 1
# each REPEATS times into a fresh directory (best and median wall time, cases per second).
# Every variant writes the same case files (fsync on, as by default).
#   bash bench/bench_study.sh [BUILD_DIR] [REPEATS] [WORK_DIR]
set -euo pipefail
build=${1:-build}
repeats=${2:-3}
work=${3:-/tmp/wakesweep-bench-study}
wakesweep=$(realpath "$build/wakesweep")
export OMPI_ALLOW_RUN_AS_ROOT=${OMPI_ALLOW_RUN_AS_ROOT:-1} OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=${OMPI_ALLOW_RUN_AS_ROOT_CONFIRM:-1}
rm -rf "$work"
mkdir -p "$work"
cat > "$work/study.yaml" <<'YAML'
study: {name: bench200, seed: 1}
base:
  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}
  flow: {u_inf: 10.0}
  motion:
    type: aeroelastic
    initial: {alpha_deg: 2.0}
  solver: {dt: 2.0e-3, t_end: 0.2}
  output: {wake_every: 50}
sweep:
  grid:
    flow.u_inf: {linspace: [5.0, 20.0, 100]}
    section.mu: [0.05, 0.1]
YAML
"$wakesweep" plan -q "$work/study.yaml" --write-cases "$work/case-files" > /dev/null
n=$(ls "$work/case-files" | wc -l)

# The variants; each writes into $out.
v_j1() { "$wakesweep" run "$work/study.yaml" -o "$out" -j 1; }
v_j2() { "$wakesweep" run "$work/study.yaml" -o "$out" -j 2; }
v_mpi2() { mpirun --oversubscribe --bind-to none -np 2 "$wakesweep" run "$work/study.yaml" -o "$out" -j 1; }
v_parallel() {
    mkdir -p "$out/cases"
    parallel --will-cite -j 2 "$wakesweep" case {} -o "$out/cases/{/.}.h5" ::: "$work"/case-files/*.yaml
}

run_variant() { # label, function
    local label=$1 fn=$2 t0 t1 files
    : > "$work/times-$fn"
    for r in $(seq 1 "$repeats"); do
        out="$work/out-$fn-$r"
        rm -rf "$out"
        t0=$(date +%s.%N)
        "$fn" > "$work/$fn-$r.log" 2>&1 || { cat "$work/$fn-$r.log" >&2; exit 1; }
        t1=$(date +%s.%N)
        echo "$t1 - $t0" | bc -l >> "$work/times-$fn"
        files=$(find "$out/cases" -name '*.h5' | wc -l)
        [ "$files" -eq "$n" ] || { echo "$label: $files case files, expected $n" >&2; exit 1; }
        rm -rf "$out"
    done
    sort -n -o "$work/times-$fn" "$work/times-$fn"
    local best median
    best=$(head -1 "$work/times-$fn")
    median=$(sed -n "$(((repeats + 1) / 2))p" "$work/times-$fn")
    printf '%-40s best %6.2f s  median %6.2f s  %6.1f cases/s\n' "$label" "$best" "$median" \
        "$(echo "$n / $best" | bc -l)"
}

echo "$n cases (100 steps each), $(nproc) cores, $repeats repeats; load before: $(cut -d' ' -f1-3 /proc/loadavg)"
run_variant "wakesweep run -j 1" v_j1
run_variant "wakesweep run -j 2" v_j2
run_variant "mpirun -np 2 wakesweep run -j 1" v_mpi2
run_variant "parallel -j 2 wakesweep case (per case)" v_parallel
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
