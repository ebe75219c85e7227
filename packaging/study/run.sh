#!/usr/bin/env bash
# The paper's studies through the packaged FMU: creates the venv and builds the FMU
# when needed, then runs `python -m lunar_study` with the arguments given, from the workspace
# root (so the default results folder is out/study). Examples:
#
#   bash packaging/study/run.sh                         # small default sweep, every core
#   bash packaging/study/run.sh --full --out out/study-full
#   bash packaging/study/run.sh --scheduler tcp://host:8786
#   bash packaging/study/run.sh --help
set -euo pipefail
source "$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/env.sh"
cd "$root"
exec "$venv/bin/python" -m lunar_study --fmu "$LRQC_FMU" "$@" </dev/null
