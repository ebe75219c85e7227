#!/usr/bin/env bash
# The Windows binaries of every FMU, run under Wine (tests/run_all.sh calls this; alone it works
# too). Builds the FMUs with both platforms (LUNAR_FMU_WIN64=require), then:
#  1. the cross-platform record on Linux (tests/every_fmu_platforms.rs: DefaultExperiments, 60 s of
#     each contact model, FMU states saved at mid-run);
#  2. cross-compiled for x86_64-pc-windows-gnu with Debian's Rust in the win64 root, run under
#     Wine as the cargo runner: the unit tests of the FMI layer (URIs) and of the importer, a
#     panic in a model caught at the C boundary, the
#     misuse catalogue and lifecycle over every FMU, the quarter car's lifecycle and misuse
#     suites, the golden results, Model Exchange, FMU state integrity, the declared-range walk,
#     and the cross-platform record (compared with Linux's, Linux states restored on Windows);
#  3. the record on Linux again, now requiring Windows' files (Windows states restored on Linux).
# Every suite loads the packaged FMUs' binaries for the platform it runs on.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"
target="${CARGO_TARGET_DIR:-$root/target}"
toolchain=packaging/toolchain/win64/toolchain.sh

step() { printf '\n--- win64: %s\n' "$*"; }

export LUNAR_FMU_WIN64=require
# The generic suites run over the registry's test models too (as tests/common/fmu.rs builds them).
export LUNAR_FMU_TEST_MODELS=1
step "packaging the FMUs with linux64 and win64 binaries"
cargo run --release --quiet -p packaging -- build | grep -E '^(fmu|ssp): ' || true
test -s "$target/fmu/LunarRoverQuarterCar.fmu"

export LUNAR_TEST_FMU_ARCHIVES="$target/fmu"
export LUNAR_PLATFORM_DIR="$target/platforms"
rm -rf "$LUNAR_PLATFORM_DIR"

step "1. the cross-platform record on linux64"
cargo test --release --quiet --test every_fmu_platforms

step "2. the Windows build of the suites, under Wine"
bash "$toolchain" cargo test --release --quiet -p fmi2 -p fmi2_importer --lib
bash "$toolchain" cargo test --release --quiet -p lunar_rover --lib -- fmu::panic_tests
LUNAR_PLATFORM_REQUIRE_OTHER=1 bash "$toolchain" cargo test --release --quiet \
    --test every_fmu_platforms --test every_fmu_misuse --test every_fmu_declared_ranges \
    --test quarter_car_lifecycle --test quarter_car_misuse --test quarter_car_golden \
    --test quarter_car_model_exchange --test quarter_car_state_integrity

step "3. the cross-platform record on linux64 again, against win64's"
LUNAR_PLATFORM_REQUIRE_OTHER=1 cargo test --release --quiet --test every_fmu_platforms -- --nocapture 2>&1 |
    grep -E 'record lines|test result|panicked|against' || { echo "the linux64 comparison failed" >&2; exit 1; }
