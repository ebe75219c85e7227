#!/usr/bin/env bash
# Coverage-guided fuzzing of the C ABI with libFuzzer (cargo-fuzz), on a nightly toolchain.
# Optional: CI never runs it (CI runs the proptest suites of tests/quarter_car_fuzz.rs).
#
#   bash tests/fuzz/run.sh                          # both targets, 10 minutes each
#   bash tests/fuzz/run.sh --time 3600 call_sequence
#   bash tests/fuzz/run.sh --merge                  # then merge the new inputs into the corpus
#
# Targets (tests/fuzz/fuzz_targets/): deserialize_state (fmi2DeSerializeFMUstate with raw and
# resealed buffers) and call_sequence (sequences of FMI calls). Their oracles are in
# tests/fuzz/src/lib.rs. Each run starts from the committed corpus (tests/fuzz/corpus/<target>)
# plus seeds made by this build (valid FMU states, whose GUID is this build's), and collects new
# inputs in target/fuzz/<target>. A crash (a violated oracle, a panic, a sanitizer report) is
# written to tests/fuzz/artifacts/<target>/ and printed with the command that replays it; the
# script then exits non-zero. Every finding must become a named regression test in
# tests/quarter_car_fuzz.rs. With --merge, the inputs that add coverage are merged (minimised) into
# the committed corpus.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$here"
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"

time_per_target=600
merge=0
targets=()
while [ $# -gt 0 ]; do
    case "$1" in
        --time) time_per_target="$2"; shift 2 ;;
        --merge) merge=1; shift ;;
        -h|--help) sed -n '2,18p' "${BASH_SOURCE[0]}"; exit 0 ;;
        deserialize_state|call_sequence) targets+=("$1"); shift ;;
        *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
    esac
done
[ ${#targets[@]} -gt 0 ] || targets=(deserialize_state call_sequence)

if ! cargo +nightly --version >/dev/null 2>&1; then
    echo "no nightly toolchain (rustup toolchain list): coverage-guided fuzzing skipped"
    exit 0
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "installing cargo-fuzz from crates.io"
    cargo install cargo-fuzz --locked
fi

work="$root/target/fuzz"
mkdir -p "$work"
echo "seeds of this build (valid FMU states, call sequences) into $work/seeds"
cargo +nightly run --release --quiet --bin make_seeds -- "$work/seeds"
cargo +nightly fuzz build --fuzz-dir .

status=0
for t in "${targets[@]}"; do
    mkdir -p "$work/$t" "corpus/$t"
    echo
    echo "=== $t: $time_per_target s"
    log="$work/$t.log"
    set +e
    cargo +nightly fuzz run --fuzz-dir . "$t" "$work/$t" "corpus/$t" "$work/seeds/$t" -- \
        -max_total_time="$time_per_target" -max_len=16384 -print_final_stats=1 \
        -timeout=30 -rss_limit_mb=4096 >"$log" 2>&1
    rc=$?
    set -e
    grep -E "^stat::|^Done " "$log" || true
    if [ "$rc" -ne 0 ]; then
        status=1
        echo "$t: FINDING (exit $rc); the end of $log:"
        grep -vE "Uses: [0-9]+" "$log" | tail -40
        ls -1 "artifacts/$t" 2>/dev/null | sed "s|^|    replay: cargo +nightly fuzz run --fuzz-dir tests/fuzz $t tests/fuzz/artifacts/$t/|"
    fi
    if [ "$merge" -eq 1 ]; then
        echo "merging new inputs of $t into corpus/$t (minimised)"
        cargo +nightly fuzz run --fuzz-dir . "$t" "corpus/$t" "$work/$t" -- -merge=1 \
            -max_len=16384 >"$work/$t.merge.log" 2>&1 || true
        tail -1 "$work/$t.merge.log"
    fi
done
exit "$status"
