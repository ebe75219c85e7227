#!/usr/bin/env bash
# The whole test suite: formatting, lints, every Rust test (physics core, FMI adapter through the
# packaged .fmu, packaging), then the Python suite (fmpy, fmutool, ecospy) in its own venv.
# Works from any directory on a fresh machine; installs what it needs (see tests/python/run.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"

step() { printf '\n=== %s\n' "$*"; }

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "build the FMU (target/fmu/LunarRoverQuarterCar.fmu)"
cargo run --release --quiet -p packaging -- build

step "cargo test (workspace)"
cargo test --workspace

step "benchmark smoke run (2 s per case: it runs and every case completes; figures unchecked)"
bench_out="$(cargo run --release --quiet --bin bench -- --duration 2 --reference-duration 2 --repeat 1)"
printf '%s\n' "$bench_out"
if grep -q "failed" <<<"$bench_out" || [ "$(grep -cE "^(Soil|SoilHysteretic|Rigid) " <<<"$bench_out")" -ne 6 ]; then
    echo "benchmark smoke run: a case failed or is missing" >&2
    exit 1
fi

step "valgrind memcheck of a full lifecycle through the C ABI"
bash tests/valgrind.sh

step "Python suite (fmpy validate, fmutool, simulate_fmu, ecospy co-simulation)"
bash tests/python/run.sh

echo
echo "all test stages passed"
