#!/bin/bash
# Slurm template: runs a wakesweep study on a cluster allocation and resumes it when the job is
# submitted again (finished cases are skipped: docs/study-file.md, "Resume").
#
#   sbatch jobs/slurm_study.sh                                  # configs/default_study.yaml
#   STUDY=configs/my_sweep.yaml OUT=out/my_sweep sbatch --export=ALL jobs/slurm_study.sh
#   RESUBMIT=1 sbatch --export=ALL jobs/slurm_study.sh           # resubmit itself until done
#
# Layout: one MPI rank per node, threads inside (-j = cores per task). One rank per core also
# works: --ntasks-per-node=<cores> --cpus-per-task=1 (then -j 1).
#
#SBATCH --job-name=wakesweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=wakesweep-%j.log
# SIGTERM to every task 120 s before the time limit: running cases stop at their next step,
# the index is written and wakesweep exits 3 (resumable). Make the margin longer than one time
# step of your longest case plus the index write.
#SBATCH --signal=TERM@120
#
# Job-array variant without MPI (each array task a deterministic slice, all into one OUT):
#   #SBATCH --array=1-8  --nodes=1 --ntasks=1 --cpus-per-task=32
#   srun "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "$SLURM_CPUS_PER_TASK" \
#        --shard "$SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT"
set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}

# The study is checked before the allocation is used for anything else (exit 2 = bad file).
"$WAKESWEEP" plan -q "$STUDY" || exit $?

# srun starts the ranks (wakesweep detects the launcher and becomes an MPI farm) and passes
# Slurm's SIGTERM to each of them. --cpu-bind=none lets each rank's threads use its cores.
srun --cpu-bind=none "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "${SLURM_CPUS_PER_TASK:-1}"
code=$?

case $code in
0) echo "wakesweep: study complete: $OUT/study.h5" ;;
1) echo "wakesweep: some cases failed (see $OUT/summary.csv; --retry-failed reruns them)" ;;
2) echo "wakesweep: invalid study file $STUDY" ;;
3)
    echo "wakesweep: stopped before the end; submit the same job again to resume"
    if [ "${RESUBMIT:-0}" = 1 ]; then sbatch --export=ALL "$0"; fi
    ;;
*) echo "wakesweep: ended with code $code (killed?); submit again to resume" ;;
esac
exit $code
