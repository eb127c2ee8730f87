#!/bin/sh
# Runs libFuzzer targets (default: all seven) for FUZZ_SECONDS each on a copy
# of their seed corpora, so that runs never modify fuzz/corpus/. Prints one
# summary line per target (coverage, executions, speed); exits 1 if any
# target found a crash, leak, timeout or out-of-memory, with the saved input
# under $FUZZ_BUILD/artifacts/TARGET/ and the command that reproduces it.
# Expects the binaries built (make -C fuzz). Logs: $FUZZ_BUILD/logs/TARGET.log.
set -u
cd "$(dirname "$0")"
seconds=${FUZZ_SECONDS:-60}
build=${FUZZ_BUILD:-build}
[ $# -gt 0 ] || set -- config override csv number survey tables data
work=$(mktemp -d "${TMPDIR:-/tmp}/stickslip-fuzz.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
mkdir -p "$build/logs"
# third-party leaks only, each explained there
LSAN_OPTIONS="suppressions=$(cd .. && pwd)/tests/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
export LSAN_OPTIONS
failed=""
for t in "$@"; do
    case $t in
        config | override) max_len=4096 ;;
        csv | survey | tables | data) max_len=16384 ;;
        number) max_len=512 ;;
        *) echo "fuzz: unknown target $t" >&2; exit 2 ;;
    esac
    bin=$build/fuzz_$t
    log=$build/logs/$t.log
    artifacts=$build/artifacts/$t
    mkdir -p "$work/$t" "$artifacts"
    cp corpus/"$t"/* "$work/$t/"
    "./$bin" -max_len=$max_len -timeout=5 -rss_limit_mb=2048 -max_total_time="$seconds" \
        -dict="$t.dict" -print_final_stats=1 -artifact_prefix="$artifacts/" "$work/$t" >"$log" 2>&1
    rc=$?
    last=$(grep -E '^#[0-9]+' "$log" | tail -n 1)
    cov=$(echo "$last" | sed -n 's/.* cov: \([0-9]*\).*/\1/p')
    ft=$(echo "$last" | sed -n 's/.* ft: \([0-9]*\).*/\1/p')
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log")
    speed=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log")
    corp=$(echo "$last" | sed -n 's/.* corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p')
    echo "fuzz $t: ${seconds}s, cov ${cov:-?} ft ${ft:-?}, ${runs:-?} runs (${speed:-?}/s), corpus ${corp:-?}"
    if [ "$rc" -ne 0 ]; then
        failed="$failed $t"
        echo "fuzz $t: FAILED (exit $rc); from $log:" >&2
        grep -E 'ERROR|SUMMARY|invariant|runtime error|Test unit written' "$log" | head -n 10 >&2
        for f in $(sed -n 's/.*Test unit written to \(.*\)/\1/p' "$log"); do
            echo "fuzz $t: reproduce with: FUZZ_VERBOSE=1 fuzz/$bin fuzz/$f" >&2
        done
    fi
done
if [ -n "$failed" ]; then
    echo "fuzz: findings in:$failed (fuzz/README.md: how to reproduce, and keep them in fuzz/crashers/)" >&2
    exit 1
fi
