#!/usr/bin/env bash
# Python half of the test suite: installs what it needs, builds the FMU if needed, runs pytest.
# Idempotent and non-interactive; works from any directory. Exit status: pytest's (5 "no tests" -> 1).
#
# Environment:
#   PYTHON    interpreter that creates the venv (default python3; the pins are for Python 3.11)
#   LRQC_FMU  test this FMU instead of target/fmu/LunarRoverQuarterCar.fmu (no cargo build then)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"

log() { printf '[tests/python] %s\n' "$*"; }
die() { printf '[tests/python] error: %s\n' "$*" >&2; exit 1; }

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo -n "$@"; else
        die "need root for: $*"; fi
}

# 1. libtbb12 (ecospy's engine links against libtbb.so.12)
if ! dpkg -s libtbb12 2>/dev/null | grep -q '^Status: install ok installed'; then
    log "installing Debian package libtbb12"
    export DEBIAN_FRONTEND=noninteractive
    as_root apt-get update -q </dev/null || die "apt-get update failed"
    as_root apt-get install -y -q libtbb12 </dev/null || die "apt-get install libtbb12 failed"
fi

# 2. the virtual environment, rebuilt when requirements.txt or the interpreter changes
python="${PYTHON:-python3}"
command -v "$python" >/dev/null || die "$python not found"
venv="$here/.venv"
marker="$venv/.requirements.sha256"
want="$( { cat "$here/requirements.txt"; "$python" -c 'import sys; print(sys.version)'; } | sha256sum | cut -d' ' -f1)"
if [ ! -x "$venv/bin/python" ] || [ ! -f "$marker" ] || [ "$(cat "$marker")" != "$want" ]; then
    log "creating $venv"
    rm -rf "$venv"
    "$python" -m venv "$venv"
    "$venv/bin/python" -m pip install --disable-pip-version-check --no-input -q -r "$here/requirements.txt" \
        </dev/null || die "pip install -r tests/python/requirements.txt failed"
    printf '%s\n' "$want" >"$marker"
fi

# 3. the FMU, rebuilt when missing or older than any of its sources
if [ -n "${LRQC_FMU:-}" ]; then
    [ -f "$LRQC_FMU" ] || die "LRQC_FMU=$LRQC_FMU does not exist"
    log "testing $LRQC_FMU"
else
    fmu="$root/target/fmu/LunarRoverQuarterCar.fmu"
    sources=()
    for p in Cargo.toml Cargo.lock build.rs src modelDescription packaging resources documentation; do
        [ -e "$p" ] && sources+=("$p")
    done
    if [ ! -f "$fmu" ] || [ -n "$(find "${sources[@]}" -newer "$fmu" -type f -print -quit 2>/dev/null)" ]; then
        command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"
        log "building the FMU: cargo run --release -p packaging"
        cargo run --release -p packaging </dev/null || die "cargo run --release -p packaging failed"
        [ -f "$fmu" ] || die "the packaging step did not produce $fmu"
    fi
fi

# 4. the tests
export PYTHONDONTWRITEBYTECODE=1
set +e
# a hung FMU call must not hold CI: faulthandler dumps the stacks after 300 s, timeout ends it at 20 min
timeout -k 10 1200 "$venv/bin/python" -m pytest -q -p no:cacheprovider -o faulthandler_timeout=300 "$here" </dev/null
status=$?
set -e
if [ "$status" -eq 5 ]; then
    log "pytest collected no tests"
    exit 1
elif [ "$status" -eq 124 ] || [ "$status" -eq 137 ]; then
    log "pytest did not finish within 20 minutes"
fi
exit "$status"
