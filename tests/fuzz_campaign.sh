#!/usr/bin/env bash
# A long fuzzing campaign of the C ABI with the proptest suites of tests/quarter_car_fuzz.rs, with
# fresh seeds (not part of CI, which runs the fixed seeds and one seed derived from the commit).
#
#   bash tests/fuzz_campaign.sh                      # 10^6 cases per property, 2 jobs, fresh seeds
#   bash tests/fuzz_campaign.sh --cases 5000000 --jobs 4
#   bash tests/fuzz_campaign.sh --seed 917 --cases 20000      # one given seed (one job)
#   bash tests/fuzz_campaign.sh --property deserialize        # or: sequence, me, all (default)
#
# Each job runs both properties (or the chosen one) with its own seed and an equal share of the
# cases. Every seed is printed before it runs, with the command that reproduces it; a failing
# case is shrunk by proptest and printed in the job's log, and the campaign exits non-zero.
# Logs: target/fuzz-campaign/<UTC time>/job-<n>.log. The coverage-guided targets (libFuzzer,
# nightly only) are run by tests/fuzz/run.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"

cases=1000000
jobs=2
seed=""
property=all
while [ $# -gt 0 ]; do
    case "$1" in
        --cases) cases="$2"; shift 2 ;;
        --jobs) jobs="$2"; shift 2 ;;
        --seed) seed="$2"; jobs=1; shift 2 ;;
        --property) property="$2"; shift 2 ;;
        -h|--help) sed -n '2,15p' "${BASH_SOURCE[0]}"; exit 0 ;;
        *) echo "unknown argument $1 (see --help)" >&2; exit 2 ;;
    esac
done
case "$property" in
    deserialize) filter=(deserialize_never_crashes_and_accepts_only_usable_buffers) ;;
    sequence) filter=(random_call_sequences_never_crash_and_keep_outputs_finite) ;;
    me) filter=(random_model_exchange_sequences_never_crash_and_keep_values_finite) ;;
    all) filter=(deserialize_never_crashes_and_accepts_only_usable_buffers
                 random_call_sequences_never_crash_and_keep_outputs_finite
                 random_model_exchange_sequences_never_crash_and_keep_values_finite) ;;
    *) echo "--property must be deserialize, sequence, me or all" >&2; exit 2 ;;
esac

echo "building the FMU and the fuzz suite (release)"
cargo run --release --quiet -p packaging -- build >/dev/null
cargo test --release --no-run --quiet --test quarter_car_fuzz

out="target/fuzz-campaign/$(date -u +%Y%m%dT%H%M%SZ)"
mkdir -p "$out"
share=$(( (cases + jobs - 1) / jobs ))
fresh_seed() { od -An -N6 -tu8 /dev/urandom | tr -d ' '; }

pids=()
for n in $(seq 1 "$jobs"); do
    s="${seed:-$(fresh_seed)}"
    echo "job $n: seed $s, $share cases per property; reproduce with"
    echo "    PROPTEST_RNG_SEED=$s PROPTEST_CASES=$share cargo test --release --test quarter_car_fuzz -- ${filter[*]}"
    (
        start=$(date +%s)
        if PROPTEST_RNG_SEED="$s" PROPTEST_CASES="$share" \
            cargo test --release --quiet --test quarter_car_fuzz -- --test-threads 1 "${filter[@]}" \
            >"$out/job-$n.log" 2>&1; then
            echo "job $n (seed $s): passed in $(( $(date +%s) - start )) s"
        else
            echo "job $n (seed $s): FAILED after $(( $(date +%s) - start )) s; log $out/job-$n.log:"
            grep -E "Test failed|minimal failing input" -A12 "$out/job-$n.log" | head -60
            exit 1
        fi
    ) &
    pids+=($!)
done
failed=0
for p in "${pids[@]}"; do
    wait "$p" || failed=1
done
if [ "$failed" -ne 0 ]; then
    echo "campaign: a job failed (logs in $out)" >&2
    exit 1
fi
echo "campaign: $jobs jobs x $share cases per property passed (logs in $out)"
