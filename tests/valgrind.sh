#!/usr/bin/env bash
# valgrind memcheck over the FMU's C ABI (lifecycles and a fuzz sample).
#
#   bash tests/valgrind.sh            # from anywhere; exits non-zero on any error or leak
#   VALGRIND_FUZZ_CASES=0 bash tests/valgrind.sh   # skip the fuzz part
#
# 1. Builds the test binaries of tests/quarter_car_state_integrity.rs, tests/quarter_car_fuzz.rs,
#    tests/quarter_car_model_exchange.rs and tests/every_fmu_misuse.rs (`cargo test --release
#    --no-run`, paths parsed from cargo's JSON messages).
# 2. Runs `valgrind_lifecycle` once natively: that builds and unpacks the FMU and checks the
#    test itself passes.
# 3. Runs `valgrind_lifecycle` under memcheck (instantiate, setup, init, 2000 doSteps,
#    get/set FMU state, serialise/deserialise, reset, free; soil and soil_hysteretic) with the
#    FMU unpacked in step 2 (LUNAR_TEST_FMU_DIR, so nothing is rebuilt under valgrind).
# 4. Runs `<fmu>::lifecycle_under_valgrind` of tests/every_fmu_misuse.rs for every FMU of
#    the workspace (WORKSPACE_FMUS, tests/common/fmu.rs: a new FMU is picked up by its name),
#    natively once to unpack the FMUs, then under memcheck: instantiate, every parameter and
#    input set, setup, init, doSteps, get/set/serialise/deserialise FMU state, reset, a state
#    restored into the reset instance, terminate, free.
# 5. Runs Model Exchange cases of tests/quarter_car_model_exchange.rs under memcheck (NULL arrays
#    and wrong sizes, event-iteration misuse, FMU-state round trips in continuous time, the
#    non-finite guarantee).
# 6. Runs both fuzz properties of tests/quarter_car_fuzz.rs under memcheck with a few cases
#    (VALGRIND_FUZZ_CASES, default 12; the properties may fail on FMU bugs they find: only
#    valgrind's verdict counts here, the test suite reports the property failures).
#
# memcheck: --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect,
# so any invalid read/write, use of uninitialised memory, or definitely/indirectly lost block
# fails the script. Installs valgrind with apt-get when it is missing.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
fuzz_cases="${VALGRIND_FUZZ_CASES:-12}"

if ! command -v valgrind >/dev/null 2>&1; then
    echo "valgrind.sh: installing valgrind" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq valgrind >/dev/null
fi
valgrind --version

json="$(cargo test --release --test quarter_car_state_integrity --test quarter_car_fuzz \
    --test quarter_car_model_exchange --test every_fmu_misuse --no-run --message-format=json)"
exe_of() {
    # The "executable" of the compiler-artifact message of test target $1.
    python3 -c '
import json, sys
name = sys.argv[1]
for line in sys.stdin:
    try:
        m = json.loads(line)
    except ValueError:
        continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") \
            and m["target"]["name"] == name and "test" in m["target"]["kind"]:
        print(m["executable"])
' "$1" <<<"$json" | tail -n 1
}
lifecycle_exe="$(exe_of quarter_car_state_integrity)"
fuzz_exe="$(exe_of quarter_car_fuzz)"
me_exe="$(exe_of quarter_car_model_exchange)"
models_exe="$(exe_of every_fmu_misuse)"
for e in "$lifecycle_exe" "$fuzz_exe" "$me_exe" "$models_exe"; do
    if [[ -z "$e" || ! -x "$e" ]]; then
        echo "valgrind.sh: cannot find a test executable in cargo's output" >&2
        exit 2
    fi
done
echo "lifecycle binary: $lifecycle_exe"
echo "fuzz binary:      $fuzz_exe"

# Where tests/common/fmu.rs unpacks the FMU for a binary: <target>/tmp/fmu-<binary name>.
target_dir="$(cargo metadata --format-version 1 --no-deps |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["target_directory"])')"
unpacked() { echo "$target_dir/tmp/fmu-$(basename "$1")"; }

echo "== native run of valgrind_lifecycle (builds and unpacks the FMU)"
"$lifecycle_exe" valgrind_lifecycle --exact --test-threads=1
fmu_dir="$(unpacked "$lifecycle_exe")"
if [[ ! -f "$fmu_dir/modelDescription.xml" ]]; then
    echo "valgrind.sh: the FMU was not unpacked into $fmu_dir" >&2
    exit 2
fi

vg=(valgrind --tool=memcheck --error-exitcode=1 --leak-check=full
    --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect
    --track-origins=yes --num-callers=30 --quiet)

echo "== memcheck: valgrind_lifecycle"
LUNAR_TEST_FMU_DIR="$fmu_dir" "${vg[@]}" \
    "$lifecycle_exe" valgrind_lifecycle --exact --test-threads=1

echo "== native run of every FMU's lifecycle_under_valgrind (unpacks every workspace FMU)"
native="$("$models_exe" lifecycle_under_valgrind --test-threads=1)"
printf '%s\n' "$native"
if ! grep -qE '^test result: ok\. [1-9][0-9]* passed' <<<"$native"; then
    echo "valgrind.sh: no lifecycle_under_valgrind test ran in $models_exe" >&2
    exit 2
fi
models_dir="$(unpacked "$models_exe")"
echo "== memcheck: lifecycle_under_valgrind of every workspace FMU"
LUNAR_TEST_FMU_DIR="$models_dir" "${vg[@]}" "$models_exe" lifecycle_under_valgrind --test-threads=1

echo "== memcheck: Model Exchange cases"
LUNAR_TEST_FMU_DIR="$fmu_dir" "${vg[@]}" "$me_exe" --test-threads=1 --exact \
    misuse_null_arrays_and_wrong_sizes misuse_event_iteration \
    fmu_states_round_trip_in_me_soil no_fmi2ok_with_a_non_finite_derivative_indicator_or_output

if [[ "$fuzz_cases" -gt 0 ]]; then
    echo "== memcheck: fuzz properties, $fuzz_cases cases each"
    # The property results are the suite's business; a non-zero exit from the test harness
    # (101) is tolerated, valgrind's own error exit code (here 99) is not.
    set +e
    PROPTEST_CASES="$fuzz_cases" PROPTEST_MAX_SHRINK_ITERS=4 LUNAR_TEST_FMU_DIR="$fmu_dir" \
        "${vg[@]/--error-exitcode=1/--error-exitcode=99}" \
        "$fuzz_exe" --test-threads=1 deserialize_never_crashes random_call_sequences random_model_exchange_sequences
    rc=$?
    set -e
    if [[ $rc -eq 99 ]]; then
        echo "valgrind.sh: memcheck reported errors or leaks in the fuzz run" >&2
        exit 1
    elif [[ $rc -ne 0 && $rc -ne 101 ]]; then
        echo "valgrind.sh: the fuzz run ended with status $rc (crash?)" >&2
        exit 1
    elif [[ $rc -eq 101 ]]; then
        echo "valgrind.sh: note: a fuzz property failed (an FMU bug, see cargo test --test quarter_car_fuzz); memcheck is clean"
    fi
fi
echo "valgrind.sh: memcheck clean"
