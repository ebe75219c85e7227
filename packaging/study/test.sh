#!/usr/bin/env bash
# Tests of the study driver and the cross-check package, in the study venv: the
# default study command end to end (figures, table, CSV), a two-worker cluster against a serial
# run bit for bit with a failing run in the sweep, the cross-check tree (fmpy's vendor-repository
# validation and a rerun from its files), then a short benchmark (runs per second, 1 and 2
# workers). Exit status: pytest's (5 "no tests" -> 1), then the benchmark's.
#
#   bash packaging/study/test.sh              # what tests/run_all.sh runs
#   STUDY_BENCH_RUNS=0 bash packaging/study/test.sh   # skip the benchmark
set -euo pipefail
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/env.sh"
cd "$root"

set +e
timeout -k 10 1200 "$venv/bin/python" -m pytest -q -p no:cacheprovider -o faulthandler_timeout=300 \
    "$study_dir/tests" </dev/null
status=$?
set -e
if [ "$status" -eq 5 ]; then
    study_log "pytest collected no tests"
    exit 1
elif [ "$status" -ne 0 ]; then
    exit "$status"
fi

bench_runs="${STUDY_BENCH_RUNS:-16}"
if [ "$bench_runs" -gt 0 ]; then
    study_log "benchmark: $bench_runs runs of 60 s on 1 and 2 workers (full size: python -m lunar_study.bench --help)"
    timeout -k 10 600 "$venv/bin/python" -m lunar_study.bench --fmu "$LRQC_FMU" --runs "$bench_runs" --duration 60 \
        --workers 1,2 </dev/null
fi
