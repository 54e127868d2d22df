#!/usr/bin/env bash
# MPI tests of `wakesweep run` (registered by tests/mpi/CMakeLists.txt).
#   run_mpi_test.sh MODE WAKESWEEP COMPARE STUDY WORKDIR
# MODE identical: -j 1 reference, then `mpirun -np 3` (one thread per rank) and `mpirun -np 2
#                 -j 2` (threads inside ranks); every case dataset must match bit for bit, and
#                 a second mpirun must skip every case.
# MODE sigterm:   SIGTERM to the ranks while the study runs (exit 3, index written), then a
#                 resume under mpirun; every case final, finished ones not re-run, the
#                 interrupted ones continued from their checkpoints (attribute resume.step),
#                 and the results bit-identical to an uninterrupted -j 1 run.
# MODE flutter:   a flutter study (tests/engine/data/flutter_flat.yaml) under `mpirun -np 3`:
#                 the root broadcasts each round's samples, so every rank asks for the same
#                 next round; cases and boundary (flutter.csv) must equal a -j 1 run's, and a
#                 second mpirun must find every evaluation done.
# MODE bifurcation: a bifurcation map (tests/engine/data/bifurcation_flat.yaml) under `mpirun
#                 -np 2`: the root broadcasts each round's rows with their cycle measures, so
#                 both ranks continue the branches alike; cases and map (bifurcation.csv) must
#                 equal a -j 1 run's, and a second mpirun must find every case done.
set -euo pipefail
mode=$1 wakesweep=$2 compare=$3 study=$4 work=$5
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mpi="mpirun --oversubscribe --bind-to none"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAILED: $*" >&2; exit 1; }

# An adaptive study (flutter search, bifurcation map) under `mpirun -np NP` against a -j 1 run:
# the cases and TABLE must be equal, the log must say FOUND (if given), and a second mpirun
# must find every case done (no case file rewritten) and give the same TABLE.
adaptive_under_mpi() {
    local astudy=$1 np=$2 table=$3 found=${4:-}
    local out="$work/np$np"
    "$wakesweep" run "$astudy" -o "$work/j1" -j 1 > "$work/j1.log" 2>&1 || fail "-j 1 run (see $work/j1.log)"
    $mpi -np "$np" "$wakesweep" run "$astudy" -o "$out" -j 1 > "$out.log" 2>&1 \
        || fail "mpirun -np $np (see $out.log)"
    grep -q "with $np ranks" "$out.log" || fail "the run did not use $np ranks"
    if [ -n "$found" ]; then grep -q "$found" "$out.log" || fail "not found under MPI: $found"; fi
    "$compare" "$work/j1" "$out" || fail "np $np cases differ from -j 1"
    cmp "$work/j1/$table" "$out/$table" || fail "$table differs from -j 1"
    local before
    before=$(ls -i "$out/cases" | sort)
    $mpi -np "$np" "$wakesweep" run "$astudy" -o "$out" -j 1 > "$out-again.log" 2>&1 \
        || fail "second mpirun"
    [ "$(ls -i "$out/cases" | sort)" = "$before" ] || fail "the second mpirun re-ran cases"
    cmp "$work/j1/$table" "$out/$table" || fail "the resumed $table differs"
}

case $mode in
identical)
    "$wakesweep" run "$study" -o "$work/j1" -j 1 > "$work/j1.log" 2>&1 || fail "-j 1 run (see $work/j1.log)"
    $mpi -np 3 "$wakesweep" run "$study" -o "$work/np3" -j 1 > "$work/np3.log" 2>&1 \
        || fail "mpirun -np 3 (see $work/np3.log)"
    grep -q "with 3 ranks" "$work/np3.log" || fail "the run did not use 3 ranks"
    "$compare" "$work/j1" "$work/np3" || fail "np 3 differs from -j 1"
    $mpi -np 2 "$wakesweep" run "$study" -o "$work/np2j2" -j 2 > "$work/np2j2.log" 2>&1 \
        || fail "mpirun -np 2 -j 2 (see $work/np2j2.log)"
    "$compare" "$work/j1" "$work/np2j2" || fail "np 2 x 2 threads differs from -j 1"
    cmp "$work/j1/summary.csv" "$work/np3/summary.csv" > /dev/null 2>&1 \
        || diff <(cut -d, -f1-4,6- "$work/j1/summary.csv") <(cut -d, -f1-4,6- "$work/np3/summary.csv") \
        || fail "the index differs (besides wall_time)"
    $mpi -np 3 "$wakesweep" run "$study" -o "$work/np3" -j 1 > "$work/np3-again.log" 2>&1 \
        || fail "second mpirun"
    grep -q "0 ran, 12 skipped" "$work/np3-again.log" || fail "the second mpirun re-ran cases"
    ;;
sigterm)
    # Longer cases so that the signal lands mid-run.
    sed -e 's/t_end: 0.2/t_end: 2.0/' "$study" > "$work/long.yaml"
    $mpi -np 3 "$wakesweep" run "$work/long.yaml" -o "$work/out" -j 1 > "$work/first.log" 2>&1 &
    pid=$!
    for _ in $(seq 1 3000); do
        n=$( (find "$work/out/cases" -name '*.h5' 2> /dev/null || true) | wc -l)
        [ "$n" -ge 3 ] && break
        sleep 0.01
    done
    # SIGTERM to every rank, as Slurm does at the end of an allocation (srun signals the tasks;
    # mpirun's own handling of a SIGTERM sent to it varies between Open MPI releases).
    ranks=$(pgrep -P "$pid" | tr '\n' ' ')
    [ -n "$ranks" ] || fail "no rank processes under mpirun"
    kill -TERM $ranks
    set +e
    wait $pid
    code=$?
    set -e
    [ "$code" -eq 3 ] || fail "exit code $code after SIGTERM (expected 3; see $work/first.log)"
    grep -q "stopped with" "$work/first.log" || fail "no interruption reported"
    [ -f "$work/out/summary.csv" ] || fail "no index after SIGTERM"
    grep -q ",interrupted," "$work/out/summary.csv" || fail "no interrupted case in the index"
    # Every interrupted case (on whichever rank) wrote its checkpoint.
    interrupted=0
    for f in "$work"/out/cases/*.h5; do
        h5dump -a /status "$f" 2> /dev/null | grep -q '"interrupted"' || continue
        interrupted=$((interrupted + 1))
        h5dump -a /checkpoint/step "$f" > /dev/null 2>&1 || fail "$f: interrupted without checkpoint"
    done
    [ "$interrupted" -ge 1 ] || fail "no interrupted case file"
    $mpi -np 3 "$wakesweep" run "$work/long.yaml" -o "$work/out" -j 1 > "$work/resume.log" 2>&1 \
        || fail "resume under mpirun (see $work/resume.log)"
    grep -q "12 cases in the study: .* 0 failed, 0 interrupted, 0 pending" "$work/resume.log" \
        || fail "not every case final after the resume"
    skipped=$(sed -n 's/.* \([0-9]*\) skipped.*/\1/p' "$work/resume.log")
    [ "$skipped" -ge 3 ] || fail "the resume re-ran finished cases (skipped $skipped)"
    resumed=0
    for f in "$work"/out/cases/*.h5; do
        h5dump -a /resume.step "$f" > /dev/null 2>&1 && resumed=$((resumed + 1))
    done
    [ "$resumed" -eq "$interrupted" ] \
        || fail "$resumed of $interrupted interrupted cases continued from their checkpoints"
    "$wakesweep" run "$work/long.yaml" -o "$work/j1" -j 1 > "$work/j1.log" 2>&1 || fail "-j 1 reference"
    "$compare" "$work/j1" "$work/out" || fail "interrupted-and-resumed results differ from -j 1"
    ;;
flutter)
    fstudy="$(dirname "$study")/../engine/data/flutter_flat.yaml"
    adaptive_under_mpi "$fstudy" 3 flutter.csv "2 of 2 boundary points found"
    ;;
bifurcation)
    bstudy="$(dirname "$study")/../engine/data/bifurcation_flat.yaml"
    adaptive_under_mpi "$bstudy" 2 bifurcation.csv
    ;;
esac
echo "ok ($mode)"
