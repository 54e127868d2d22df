#!/bin/bash
# Slurm template, MPI across nodes: one wakesweep rank per node, threads inside it; resumes
# when submitted again (finished cases are skipped: docs/study-file.md, "Resume").
#
#   sbatch jobs/slurm_study.sh                                  # configs/default_study.yaml
#   STUDY=configs/my_sweep.yaml OUT=out/my_sweep sbatch --export=ALL jobs/slurm_study.sh
#   RESUBMIT=1 sbatch --export=ALL jobs/slurm_study.sh          # resubmit itself until done
#   MODULES="openmpi hdf5" sbatch --export=ALL jobs/slurm_study.sh
#
# Layout: --ntasks-per-node ranks per node, each with --cpus-per-task cores and as many threads
# (-j). One rank per core also works: --ntasks-per-node=<cores> --cpus-per-task=1.
# Without MPI (or for independent slices) use the job array, jobs/slurm_array.sh.
#
#SBATCH --job-name=wakesweep
#SBATCH --nodes=2
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=04:00:00
#SBATCH --output=wakesweep-%j.log
# Site settings: remove one '#' to use them.
##SBATCH --account=<project>
##SBATCH --partition=<partition>
##SBATCH --qos=<qos>
# SIGTERM to every task 120 s before the time limit: running cases stop at their next step,
# the index is written and wakesweep exits 3 (resumable). Make the margin longer than one time
# step of your longest case plus the index write.
#SBATCH --signal=TERM@120
set -uo pipefail
cd "${SLURM_SUBMIT_DIR:-.}"
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}
# The site's MPI plugin of srun (`srun --mpi=list`): pmix, or pmi2 for MPICH-like MPIs.
SRUN_MPI=${SRUN_MPI:-pmix}
# Modules the binary was built with, e.g. MODULES="gcc openmpi hdf5".
MODULES=${MODULES:-}
# This script by the path sbatch was given (Slurm runs a copy of it, so $0 will not do).
JOB_SCRIPT=${JOB_SCRIPT:-jobs/slurm_study.sh}
CPUS=${SLURM_CPUS_PER_TASK:-1}

if [ -n "$MODULES" ]; then
    # shellcheck disable=SC2086
    module load $MODULES || exit 2
fi

# The study is checked before the allocation is used for anything else (exit 2 = bad file).
"$WAKESWEEP" plan -q "$STUDY" || exit $?

# Since Slurm 22.05 srun no longer inherits --cpus-per-task from the allocation: pass it (and
# SRUN_CPUS_PER_TASK, which newer srun reads), or every rank gets one core for its -j threads.
# --mpi connects the ranks into one MPI world (without it each rank would run the whole study:
# wakesweep refuses to start then). --cpu-bind=cores pins each rank to its own cores, which its
# threads share. srun passes Slurm's SIGTERM on to every rank.
export SRUN_CPUS_PER_TASK=$CPUS
srun --mpi="$SRUN_MPI" --cpus-per-task="$CPUS" --cpu-bind=cores \
    "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "$CPUS"
code=$?

case $code in
0) echo "wakesweep: study complete: $OUT/study.h5" ;;
1) echo "wakesweep: some cases failed (see $OUT/summary.csv; --retry-failed reruns them)" ;;
2) echo "wakesweep: invalid study file $STUDY, or the ranks are not connected by MPI (see above)" ;;
3)
    echo "wakesweep: stopped before the end; submit the same job again to resume"
    if [ "${RESUBMIT:-0}" = 1 ]; then
        # afterany: the next job starts only once this one has left the directory.
        sbatch --export=ALL --dependency="afterany:${SLURM_JOB_ID:?}" "$JOB_SCRIPT"
    fi
    ;;
4) echo "wakesweep: $OUT is in use by another run (its lock); not resubmitted" ;;
*) echo "wakesweep: ended with code $code (killed?); submit again to resume" ;;
esac
exit $code
