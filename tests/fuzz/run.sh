#!/usr/bin/env bash
# Replay each fuzz target's corpus (tests/fuzz/corpus/TARGET: seeds and the
# inputs fuzzing found, kept as regressions), then fuzz it for SECONDS.
# Any crash, sanitizer report, leak, timeout (10 s an input) or abort of a
# harness (a NaN where a value must be) fails the run; its input is saved
# in BUILD/fuzz-artifacts/TARGET/ (add it to the corpus with the fix).
#
#   bash tests/fuzz/run.sh BUILD SECONDS [TARGET...]
#
# New inputs that widen the coverage go to BUILD/fuzz-corpus/TARGET, not to
# the repository. Dictionaries: design.dict (design and settings files),
# csv.dict (profile, friction, bench), options.dict.
set -u
BUILD=${1:?usage: run.sh BUILD SECONDS [TARGET...]}
SECONDS_EACH=${2:?usage: run.sh BUILD SECONDS [TARGET...]}
shift 2
SRC=$(cd "$(dirname "$0")/../.." && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
    for d in "$SRC"/tests/fuzz/corpus/*/; do targets+=("$(basename "$d")"); done
fi
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:halt_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
failed=0
for t in "${targets[@]}"; do
    bin=$BUILD/fuzz_$t
    seeds=$SRC/tests/fuzz/corpus/$t
    [ -x "$bin" ] || { echo "fuzz: no $bin (make fuzz-build)" >&2; failed=$((failed + 1)); continue; }
    art=$BUILD/fuzz-artifacts/$t/
    work=$BUILD/fuzz-corpus/$t
    mkdir -p "$art" "$work"
    log=$BUILD/fuzz-$t.log
    case $t in
    design | settings | study) dict=(-dict="$SRC/tests/fuzz/design.dict") ;;
    bench | profile | friction) dict=(-dict="$SRC/tests/fuzz/csv.dict") ;;
    options) dict=(-dict="$SRC/tests/fuzz/options.dict") ;;
    *) dict=() ;;
    esac
    start=$(date +%s)
    # replay: each input of the corpus once
    mapfile -t inputs < <(find "$seeds" -type f | sort)
    if ! "$bin" -timeout=10 -rss_limit_mb=2048 -close_fd_mask=3 -artifact_prefix="$art" \
        "${inputs[@]}" >"$log" 2>&1; then
        echo "fuzz $t: replay FAILED (see $log)"
        tail -30 "$log"
        failed=$((failed + 1))
        continue
    fi
    replay=$(($(date +%s) - start))
    if [ "$SECONDS_EACH" -eq 0 ]; then
        echo "fuzz $t: replayed ${#inputs[@]} inputs in ${replay} s"
        continue
    fi
    if "$bin" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -close_fd_mask=3 \
        -print_final_stats=1 -artifact_prefix="$art" "${dict[@]}" "$work" "$seeds" >>"$log" 2>&1; then
        execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
        cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
        echo "fuzz $t: replayed ${#inputs[@]} inputs in ${replay} s; fuzzed ${SECONDS_EACH} s, ${execs:-?} runs, ${cov:-cov: ?}, $(ls "$work" | wc -l) new inputs"
    else
        echo "fuzz $t: FAILED (see $log; input saved in $art)"
        grep -E '^(==[0-9]+==ERROR|SUMMARY|fuzz: |.*runtime error)' "$log" | head -10
        failed=$((failed + 1))
    fi
done
echo "fuzz: ${#targets[@]} targets, $failed failed"
[ "$failed" -eq 0 ]
