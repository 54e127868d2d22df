#!/bin/bash
# Workstation template: runs a wakesweep study on this machine, on its usable cores (threads), or on
# NP MPI ranks, and resumes it when run again. Ctrl-C stops it cleanly (exit 3).
#
#   bash jobs/local_study.sh                                    # configs/default_study.yaml
#   STUDY=configs/my_sweep.yaml OUT=out/my_sweep bash jobs/local_study.sh
#   NP=4 JOBS=1 bash jobs/local_study.sh                        # mpirun -np 4, one thread each
#   RETRIES=3 bash jobs/local_study.sh                          # rerun after an interruption
#   nohup bash jobs/local_study.sh > study.log 2>&1 &           # a plain log (no progress bar)
set -uo pipefail
cd "$(dirname "$0")/.."
STUDY=${STUDY:-configs/default_study.yaml}
OUT=${OUT:-out/$(basename "$STUDY" .yaml)}
WAKESWEEP=${WAKESWEEP:-./build/wakesweep}
# Threads per process; unset = wakesweep's default (the CPUs it may use: affinity mask and
# cgroup quota, shared by the ranks).
JOBS=${JOBS:-}
NP=${NP:-1}
RETRIES=${RETRIES:-0}

"$WAKESWEEP" plan -q "$STUDY" || exit $?
attempt=0
while true; do
    if [ "$NP" -gt 1 ]; then
        mpirun -np "$NP" --bind-to none "$WAKESWEEP" run "$STUDY" -o "$OUT" ${JOBS:+-j "$JOBS"}
    else
        "$WAKESWEEP" run "$STUDY" -o "$OUT" ${JOBS:+-j "$JOBS"}
    fi
    code=$?
    # 3 = interrupted (e.g. a SIGTERM from outside): resume, up to RETRIES times.
    [ $code -eq 3 ] && [ $attempt -lt "$RETRIES" ] || break
    attempt=$((attempt + 1))
    echo "wakesweep: interrupted; resuming ($attempt/$RETRIES)"
done
echo "wakesweep: exit code $code; outputs in $OUT (study.h5, summary.csv, cases/)"
exit $code
