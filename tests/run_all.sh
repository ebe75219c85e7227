#!/usr/bin/env bash
# The whole test suite: formatting, lints, every Rust test (physics core, FMI adapter through the
# packaged .fmu, packaging), then the Python suite (fmpy, fmutool, ecospy) in its own venv, then
# the study driver and the cross-check package (packaging/study, its own venv).
# Works from any directory on a fresh machine; installs what it needs (see tests/python/run.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"

step() { printf '\n=== [%d s] %s\n' "$SECONDS" "$*"; }

# Every FMU carries linux64 and win64 binaries here: a win64 toolchain that cannot be made fails
# the suite (a local build without it says so and packages linux64 alone).
export LUNAR_FMU_WIN64=require
# Every packaging build here includes the registry's test models (SpringDamper), so that every
# generic suite, Rust, Wine and Python, also runs over an FMU that is no part of the product.
export LUNAR_FMU_TEST_MODELS=1

step "cargo fmt --check"
cargo fmt --all -- --check

step "cargo clippy (all targets, warnings are errors)"
cargo clippy --workspace --all-targets --quiet -- -D warnings

step "cargo doc (the workspace's crates, warnings are errors: every intra-doc link resolves)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps --quiet

step "build the FMUs (target/fmu/*.fmu: linux64 and win64 binaries, the test models too; the win64 toolchain is made on first use)"
cargo run --release --quiet -p packaging -- build

step "cargo test (workspace)"
cargo test --workspace

step "fuzzing with a seed derived from the commit (the fixed seeds ran above)"
# A new seed for every commit, printed so that a failure reproduces; long campaigns with fresh
# seeds: tests/fuzz_campaign.sh. The cases per property keep this stage near a minute.
fuzz_cases="${LUNAR_FUZZ_CASES:-5000}"
if commit="$(git rev-parse HEAD 2>/dev/null)"; then
    fuzz_seed=$((16#${commit:0:12}))
    echo "fuzz seed $fuzz_seed (commit ${commit:0:12}), $fuzz_cases cases per property; reproduce with"
else
    fuzz_seed=917
    echo "not a git checkout: fuzz seed $fuzz_seed, $fuzz_cases cases per property; reproduce with"
fi
echo "    PROPTEST_RNG_SEED=$fuzz_seed PROPTEST_CASES=$fuzz_cases cargo test --release --test quarter_car_fuzz"
PROPTEST_RNG_SEED="$fuzz_seed" PROPTEST_CASES="$fuzz_cases" \
    cargo test --release --quiet --test quarter_car_fuzz -- \
    deserialize_never_crashes_and_accepts_only_usable_buffers \
    random_call_sequences_never_crash_and_keep_outputs_finite \
    random_model_exchange_sequences_never_crash_and_keep_values_finite
echo "    PROPTEST_RNG_SEED=$fuzz_seed PROPTEST_CASES=$((fuzz_cases / 5)) cargo test --release --test every_fmu_fuzz"
PROPTEST_RNG_SEED="$fuzz_seed" PROPTEST_CASES="$((fuzz_cases / 5))" \
    cargo test --release --quiet --test every_fmu_fuzz

step "benchmark smoke run (2 s per case: it runs and every case completes; figures unchecked)"
bench_out="$(cargo run --release --quiet --bin bench -- --duration 2 --reference-duration 2 --repeat 1)"
printf '%s\n' "$bench_out"
if grep -q "failed" <<<"$bench_out" || [ "$(grep -cE "^(Soil|SoilHysteretic|Rigid) " <<<"$bench_out")" -ne 6 ] \
    || [ "$(grep -cE "^FMI/(Soil|SoilHysteretic|Rigid) " <<<"$bench_out")" -ne 3 ]; then
    echo "benchmark smoke run: a case failed or is missing" >&2
    exit 1
fi

step "rover system: LunarRover.ssp against the monolithic rover (convergence tables, speed of both; 2 s runs)"
rover_out="$(mktemp -d)"
cargo run --release --quiet -p packaging -- rover --stop 2 --out "$rover_out" | grep -v "^binary \|^fmu: \|^cross-check"
test -s "$rover_out/LunarRover.svg" && test -s "$rover_out/LunarRover.csv"
rm -rf "$rover_out"

step "the win64 binaries under Wine (suites cross-compiled for Windows; the same numbers and portable states on both platforms)"
bash tests/win64/run.sh

step "valgrind memcheck of a full lifecycle through the C ABI"
bash tests/valgrind.sh

step "Python suite (fmpy validate, fmutool, simulate_fmu, ecospy co-simulation)"
bash tests/python/run.sh

step "study driver and cross-check package (packaging/study: default sweep on dask, cluster = serial, fmpy cross-check, runs/s)"
bash packaging/study/test.sh

echo
echo "all test stages passed in $SECONDS s"
