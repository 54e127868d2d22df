#!/bin/bash
# Slurm job-array template, no MPI: each array task runs one deterministic slice of the study
# (--shard i/N) on one node, all into the same OUT; resumes when submitted again.
#
#   sbatch jobs/slurm_array.sh
#   STUDY=configs/my_sweep.yaml OUT=out/my_sweep sbatch --export=ALL --array=1-16 jobs/slurm_array.sh
#   RESUBMIT=1 sbatch --export=ALL jobs/slurm_array.sh   # a timed-out task resubmits itself only
#
# Slice i of N is the array task's position in the array (any --array=a-b range works); N is
# the number of tasks. Flutter studies cannot be sharded (each round needs the one before):
# run them with MPI (jobs/slurm_study.sh). When all tasks have ended, one more
# `wakesweep run STUDY -o OUT` (no --shard; everything is skipped) writes the full index.
#
#SBATCH --job-name=wakesweep-array
#SBATCH --array=1-8
#SBATCH --nodes=1
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=wakesweep-%A_%a.log
# Site settings: remove one '#' to use them.
##SBATCH --account=<project>
##SBATCH --partition=<partition>
##SBATCH --qos=<qos>
#SBATCH --signal=TERM@120
set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}
MODULES=${MODULES:-}
JOB_SCRIPT=${JOB_SCRIPT:-jobs/slurm_array.sh}
CPUS=${SLURM_CPUS_PER_TASK:-1}
# SHARD is set by a resubmission (which is an array of one task, so it cannot be recomputed).
if [ -z "${SHARD:-}" ]; then
    task=${SLURM_ARRAY_TASK_ID:?not an array job: submit with --array}
    SHARD="$((task - ${SLURM_ARRAY_TASK_MIN:-1} + 1))/${SLURM_ARRAY_TASK_COUNT:?}"
fi

if [ -n "$MODULES" ]; then
    # shellcheck disable=SC2086
    module load $MODULES || exit 2
fi
"$WAKESWEEP" plan -q "$STUDY" || exit $?

export SRUN_CPUS_PER_TASK=$CPUS
srun --ntasks=1 --cpus-per-task="$CPUS" --cpu-bind=cores \
    "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "$CPUS" --shard "$SHARD"
code=$?

case $code in
0) echo "wakesweep: shard $SHARD complete" ;;
1) echo "wakesweep: shard $SHARD: some cases failed (see $OUT/summary.csv)" ;;
2) echo "wakesweep: invalid study file $STUDY or --shard $SHARD" ;;
3)
    echo "wakesweep: shard $SHARD stopped before the end; submit it again to resume"
    if [ "${RESUBMIT:-0}" = 1 ]; then
        # This task only (an array of one, told its slice), after this task has ended.
        me="${SLURM_ARRAY_JOB_ID:-${SLURM_JOB_ID:?}}_${SLURM_ARRAY_TASK_ID:-0}"
        sbatch --export=ALL,SHARD="$SHARD" --array="${SLURM_ARRAY_TASK_ID:-0}" \
            --dependency="afterany:$me" "$JOB_SCRIPT"
    fi
    ;;
4) echo "wakesweep: shard $SHARD of $OUT is in use by another run (its lock); not resubmitted" ;;
*) echo "wakesweep: shard $SHARD ended with code $code (killed?); submit again to resume" ;;
esac
exit $code
