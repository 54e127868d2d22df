#!/bin/bash
# PBS Pro / Torque template: runs a wakesweep study and resumes it when resubmitted (finished
# cases are skipped: docs/study-file.md, "Resume").
#
#   qsub jobs/pbs_study.sh
#   qsub -v STUDY=configs/my_sweep.yaml,OUT=out/my_sweep jobs/pbs_study.sh
#
# Layout: one MPI rank per node with threads (select=N:ncpus=C:mpiprocs=1). One rank per core
# also works (mpiprocs=C, and JOBS=1).
#
#PBS -N wakesweep
#PBS -l select=2:ncpus=32:mpiprocs=1
#PBS -l walltime=04:00:00
#PBS -j oe
set -uo pipefail
cd "${PBS_O_WORKDIR:-.}"
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}
NRANKS=$(sort -u "${PBS_NODEFILE:-/dev/null}" 2> /dev/null | wc -l)
NRANKS=${NRANKS:-1}
[ "$NRANKS" -ge 1 ] || NRANKS=1
JOBS=${JOBS:-${NCPUS:-$(nproc)}}

"$WAKESWEEP" plan -q "$STUDY" || exit $?

# At the walltime PBS sends SIGTERM to the job (then SIGKILL after its kill_delay). mpirun
# runs in the background so that this shell can pass the SIGTERM on to the ranks at once
# (they stop cleanly, write the index and exit 3). `qsig -s TERM <job>` does the same by hand.
mpirun -np "$NRANKS" --map-by ppr:1:node --bind-to none \
    "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "$JOBS" &
mpirun_pid=$!
trap 'pkill -TERM -P "$mpirun_pid"; kill -TERM "$mpirun_pid" 2> /dev/null' TERM INT
wait "$mpirun_pid"
code=$?
[ $code -ge 128 ] && wait "$mpirun_pid" && code=$? # the trap interrupted the first wait

case $code in
0) echo "wakesweep: study complete: $OUT/study.h5" ;;
1) echo "wakesweep: some cases failed (see $OUT/summary.csv; --retry-failed reruns them)" ;;
2) echo "wakesweep: invalid study file $STUDY" ;;
3) echo "wakesweep: stopped before the end; qsub the same job again to resume" ;;
*) echo "wakesweep: ended with code $code; qsub again to resume" ;;
esac
exit $code
