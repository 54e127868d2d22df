#!/bin/bash
# The cluster scripts of jobs/ run against stub schedulers: stub sbatch/srun/qsub/mpirun/module
# commands on PATH record the flags and environment they receive, and a stub wakesweep exits
# with a chosen code, so that each script's launch line, CPU binding, sharding, exit-code
# handling and resubmission are checked here without a cluster. The last Slurm check runs the
# real wakesweep under an srun stub that starts two unconnected copies (srun without --mpi):
# wakesweep must refuse (exit 2) before writing anything.
#
#   bash tests/jobs/test_jobs.sh SOURCE_DIR [WAKESWEEP_BINARY]
set -uo pipefail
SRC=$(cd "${1:?usage: test_jobs.sh SOURCE_DIR [WAKESWEEP]}" && pwd)
REAL_WAKESWEEP=${2:-}
[ -z "$REAL_WAKESWEEP" ] || REAL_WAKESWEEP=$(cd "$(dirname "$REAL_WAKESWEEP")" && pwd)/$(basename "$REAL_WAKESWEEP")
WORK=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$WORK"' EXIT
STUBS=$WORK/bin
mkdir -p "$STUBS"
export STUB_LOG=$WORK/log
failures=0

fail() {
    echo "FAIL: $*"
    failures=$((failures + 1))
}
expect_log() { # PATTERN (fixed string) that some log line must contain
    grep -qF -- "$1" "$STUB_LOG" || fail "no log line with: $1"
}
reject_log() {
    if grep -qF -- "$1" "$STUB_LOG"; then fail "unexpected log line with: $1"; fi
}

# Every stub writes "<name> <args...>" and the variables the scripts are meant to set.
stub() { # NAME BODY
    cat > "$STUBS/$1" << STUB
#!/bin/bash
echo "$1 \$*" >> "\$STUB_LOG"
echo "$1 env SRUN_CPUS_PER_TASK=\${SRUN_CPUS_PER_TASK:-} SHARD=\${SHARD:-}" >> "\$STUB_LOG"
$2
STUB
    chmod +x "$STUBS/$1"
}
stub sbatch 'exit 0'
stub qsub 'exit 0'
stub module 'exit 0'
# srun/mpirun: drop their own options, then run the command (once).
stub srun 'while [[ "${1:-}" == -* ]]; do shift; done; "$@"'
stub mpirun '
args=()
while [ $# -gt 0 ]; do
    case $1 in
    -np | --map-by | --bind-to) shift 2 ;;
    -*) shift ;;
    *) break ;;
    esac
done
# Like mpirun: a SIGTERM is passed on to the ranks, which stop cleanly (exit 3).
"$@" & child=$!
trap "stopping=1; kill -TERM $child" TERM
while true; do
    stopping=0
    wait $child; code=$?
    [ $code -gt 128 ] && [ $stopping = 1 ] || break
done
exit $code'
# wakesweep: `plan` succeeds; `run` exits WAKESWEEP_STUB_EXIT, or with WAKESWEEP_STUB_SLEEP
# waits for a SIGTERM and then exits 3 (a clean stop).
stub wakesweep '
[ "$1" = plan ] && exit 0
if [ -n "${WAKESWEEP_STUB_SLEEP:-}" ]; then
    touch "$STUB_LOG.running"
    sleep "$WAKESWEEP_STUB_SLEEP" & sleeper=$!
    trap "kill $sleeper; exit 3" TERM
    wait $sleeper
    exit 0
fi
exit "${WAKESWEEP_STUB_EXIT:-0}"'
export PATH="$STUBS:$PATH"
export WAKESWEEP=$STUBS/wakesweep

slurm_env() {
    env -i PATH="$PATH" HOME="$WORK" STUB_LOG="$STUB_LOG" WAKESWEEP="$WAKESWEEP" \
        SLURM_SUBMIT_DIR="$WORK" SLURM_JOB_ID=1234 SLURM_CPUS_PER_TASK=32 "$@"
}

# --- jobs/slurm_study.sh: MPI across nodes --------------------------------------------------
: > "$STUB_LOG"
slurm_env WAKESWEEP_STUB_EXIT=0 STUDY=s.yaml OUT=o MODULES="gcc openmpi" \
    bash "$SRC/jobs/slurm_study.sh" > "$WORK/out" 2>&1
code=$?
[ $code -eq 0 ] || fail "slurm_study.sh: exit $code after a complete run"
expect_log "module load gcc openmpi"
expect_log "srun --mpi=pmix --cpus-per-task=32 --cpu-bind=cores $WAKESWEEP run s.yaml -o o -j 32"
expect_log "wakesweep env SRUN_CPUS_PER_TASK=32"
reject_log "sbatch"
grep -q "study complete: o/study.h5" "$WORK/out" || fail "slurm_study.sh: no completion line"

: > "$STUB_LOG"
slurm_env WAKESWEEP_STUB_EXIT=3 RESUBMIT=1 SRUN_MPI=pmi2 STUDY=s.yaml OUT=o \
    bash "$SRC/jobs/slurm_study.sh" > "$WORK/out" 2>&1
code=$?
[ $code -eq 3 ] || fail "slurm_study.sh: exit $code, not wakesweep's 3"
expect_log "srun --mpi=pmi2 "
expect_log "sbatch --export=ALL --dependency=afterany:1234 jobs/slurm_study.sh"
grep -q "submit the same job again" "$WORK/out" || fail "slurm_study.sh: no resume hint"

: > "$STUB_LOG"
slurm_env WAKESWEEP_STUB_EXIT=1 RESUBMIT=1 bash "$SRC/jobs/slurm_study.sh" > /dev/null 2>&1
[ $? -eq 1 ] || fail "slurm_study.sh: a failed case must exit 1"
reject_log "sbatch" # only a stop (3) resubmits

# --- jobs/slurm_array.sh: one shard per array task ------------------------------------------
: > "$STUB_LOG"
slurm_env WAKESWEEP_STUB_EXIT=0 SLURM_ARRAY_JOB_ID=99 SLURM_ARRAY_TASK_ID=5 \
    SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_COUNT=4 STUDY=s.yaml OUT=o \
    bash "$SRC/jobs/slurm_array.sh" > /dev/null 2>&1
[ $? -eq 0 ] || fail "slurm_array.sh: exit code"
expect_log "srun --ntasks=1 --cpus-per-task=32 --cpu-bind=cores $WAKESWEEP run s.yaml -o o -j 32 --shard 3/4"
grep -q -- "--nodes=1" "$SRC/jobs/slurm_array.sh" || fail "slurm_array.sh: not one node per task"

: > "$STUB_LOG"
slurm_env WAKESWEEP_STUB_EXIT=3 RESUBMIT=1 SLURM_ARRAY_JOB_ID=99 SLURM_ARRAY_TASK_ID=5 \
    SLURM_ARRAY_TASK_MIN=3 SLURM_ARRAY_TASK_COUNT=4 STUDY=s.yaml OUT=o \
    bash "$SRC/jobs/slurm_array.sh" > /dev/null 2>&1
[ $? -eq 3 ] || fail "slurm_array.sh: exit code after a stop"
# Only this task, told its slice, after it has ended (not the whole array again).
expect_log "sbatch --export=ALL,SHARD=3/4 --array=5 --dependency=afterany:99_5 jobs/slurm_array.sh"
[ "$(grep -c '^sbatch --' "$STUB_LOG")" -eq 1 ] || fail "slurm_array.sh: more than one sbatch"

: > "$STUB_LOG" # the resubmitted task: an array of one, SHARD from the environment
slurm_env WAKESWEEP_STUB_EXIT=0 SHARD=3/4 SLURM_ARRAY_JOB_ID=120 SLURM_ARRAY_TASK_ID=5 \
    SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=1 STUDY=s.yaml OUT=o \
    bash "$SRC/jobs/slurm_array.sh" > /dev/null 2>&1
expect_log "--shard 3/4"

# --- jobs/pbs_study.sh: PBS Pro, SIGTERM at the walltime --------------------------------------
printf 'n1\nn1\nn2\nn2\n' > "$WORK/nodefile"
pbs_env() {
    env -i PATH="$PATH" HOME="$WORK" STUB_LOG="$STUB_LOG" WAKESWEEP="$WAKESWEEP" \
        PBS_O_WORKDIR="$WORK" PBS_JOBID=42.pbs PBS_NODEFILE="$WORK/nodefile" NCPUS=16 "$@"
}
: > "$STUB_LOG"
pbs_env WAKESWEEP_STUB_EXIT=0 STUDY=s.yaml OUT=o bash "$SRC/jobs/pbs_study.sh" > /dev/null 2>&1
[ $? -eq 0 ] || fail "pbs_study.sh: exit code"
expect_log "mpirun -np 2 --map-by ppr:1:node --bind-to none $WAKESWEEP run s.yaml -o o -j 16"

: > "$STUB_LOG"
rm -f "$STUB_LOG.running"
# (exec: $! must be the script's shell, which PBS signals, not a subshell around it)
(exec env -i PATH="$PATH" HOME="$WORK" STUB_LOG="$STUB_LOG" WAKESWEEP="$WAKESWEEP" \
    PBS_O_WORKDIR="$WORK" PBS_JOBID=42.pbs PBS_NODEFILE="$WORK/nodefile" NCPUS=16 \
    WAKESWEEP_STUB_SLEEP=60 RESUBMIT=1 STUDY=s.yaml OUT=o \
    bash "$SRC/jobs/pbs_study.sh" > "$WORK/out" 2>&1) &
job=$!
for _ in $(seq 100); do
    [ -e "$STUB_LOG.running" ] && break
    sleep 0.1
done
sleep 0.2
kill -TERM $job # what PBS does at the walltime
wait $job
code=$?
[ $code -eq 3 ] || fail "pbs_study.sh: exit $code after SIGTERM, not wakesweep's 3"
grep -q "stopped before the end; qsub the same job again" "$WORK/out" ||
    fail "pbs_study.sh: the 'stopped, resubmit' branch did not run"
expect_log "qsub -W depend=afterany:42.pbs -v STUDY=s.yaml,OUT=o,RESUBMIT=1 jobs/pbs_study.sh"

# --- the real wakesweep under srun without --mpi: two unconnected copies --------------------
if [ -n "$REAL_WAKESWEEP" ]; then
    stub srun '
n=2
while [[ "${1:-}" == -* ]]; do shift; done
for i in $(seq 0 $((n - 1))); do
    SLURM_STEP_NUM_TASKS=$n SLURM_PROCID=$i "$@" > "$STUB_LOG.task$i" 2>&1 &
done
code=0
for job in $(jobs -p); do wait "$job" || code=$?; done
exit $code'
    cp "$SRC/tests/mpi/study.yaml" "$WORK/study.yaml"
    : > "$STUB_LOG"
    slurm_env WAKESWEEP="$REAL_WAKESWEEP" STUDY=study.yaml OUT=o bash "$SRC/jobs/slurm_study.sh" \
        > "$WORK/out" 2>&1
    code=$?
    [ $code -eq 2 ] || fail "real wakesweep under srun without MPI: exit $code, not 2"
    grep -q "one of 2 tasks (SLURM_STEP_NUM_TASKS=2)" "$STUB_LOG.task0" ||
        fail "real wakesweep: no refusal message: $(cat "$STUB_LOG.task0")"
    [ ! -e "$WORK/o" ] || fail "real wakesweep: wrote $WORK/o although it refused"
fi

if [ $failures -gt 0 ]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "jobs/ scripts: all checks passed"
