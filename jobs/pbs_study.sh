#!/bin/bash
# PBS Pro / OpenPBS template (not Torque: `select=` and NCPUS are PBS Pro's; on Torque write
# `-l nodes=2:ppn=32` and set JOBS): runs a wakesweep study on MPI ranks and resumes it when
# submitted again (finished cases are skipped: docs/study-file.md, "Resume").
#
#   qsub jobs/pbs_study.sh
#   qsub -v STUDY=configs/my_sweep.yaml,OUT=out/my_sweep jobs/pbs_study.sh
#   qsub -v RESUBMIT=1,MODULES="openmpi hdf5" jobs/pbs_study.sh
#
# Layout: one MPI rank per node with threads (select=N:ncpus=C:mpiprocs=1). One rank per core
# also works (mpiprocs=C, and JOBS=1).
#
#PBS -N wakesweep
#PBS -l select=2:ncpus=32:mpiprocs=1
#PBS -l walltime=04:00:00
#PBS -j oe
# Site settings: remove one '#' to use them.
##PBS -A <project>
##PBS -q <queue>
set -uo pipefail
cd "${PBS_O_WORKDIR:-.}"
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}
MODULES=${MODULES:-}
JOB_SCRIPT=${JOB_SCRIPT:-jobs/pbs_study.sh}
NRANKS=$(sort -u "${PBS_NODEFILE:-/dev/null}" 2> /dev/null | wc -l)
[ "${NRANKS:-0}" -ge 1 ] || NRANKS=1
JOBS=${JOBS:-${NCPUS:-$(nproc)}}

if [ -n "$MODULES" ]; then
    # shellcheck disable=SC2086
    module load $MODULES || exit 2
fi
"$WAKESWEEP" plan -q "$STUDY" || exit $?

# At the walltime PBS sends SIGTERM to the job (then SIGKILL after its kill_delay). mpirun
# runs in the background so that this shell can pass the SIGTERM on to the ranks at once
# (they stop cleanly, write the index and exit 3). `qsig -s TERM <job>` does the same by hand.
mpirun -np "$NRANKS" --map-by ppr:1:node --bind-to none \
    "$WAKESWEEP" run "$STUDY" -o "$OUT" -j "$JOBS" &
mpirun_pid=$!
trap 'stopping=1; kill -TERM "$mpirun_pid" 2> /dev/null' TERM INT
# A trapped signal ends `wait` early with 128+signal: then wait again for mpirun itself, so that
# code is wakesweep's (3 after a clean stop), not the shell's 143.
while true; do
    stopping=0
    wait "$mpirun_pid"
    code=$?
    [ $code -gt 128 ] && [ $stopping = 1 ] || break
done

case $code in
0) echo "wakesweep: study complete: $OUT/study.h5" ;;
1) echo "wakesweep: some cases failed (see $OUT/summary.csv; --retry-failed reruns them)" ;;
2) echo "wakesweep: invalid study file $STUDY, or the ranks are not connected by MPI (see above)" ;;
3)
    echo "wakesweep: stopped before the end; qsub the same job again to resume"
    if [ "${RESUBMIT:-0}" = 1 ]; then
        qsub -W depend="afterany:${PBS_JOBID:?}" -v "STUDY=$STUDY,OUT=$OUT,RESUBMIT=1" "$JOB_SCRIPT"
    fi
    ;;
4) echo "wakesweep: $OUT is in use by another run (its lock); not resubmitted" ;;
*) echo "wakesweep: ended with code $code; qsub again to resume" ;;
esac
exit $code
