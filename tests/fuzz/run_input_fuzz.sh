#!/bin/sh
# Runs each input fuzz target (file readers, protocol reader) for SECONDS, one at a time at low
# priority, seeded from tests/fuzz/corpus/TARGET; prints each target's executions and findings.
# Usage: tests/fuzz/run_input_fuzz.sh BUILD_DIR SECONDS [TARGET...]
set -eu
build=$1
seconds=$2
shift 2
targets=${*:-"fuzz_scene_file fuzz_hand_file fuzz_calibration_file fuzz_config fuzz_recording fuzz_protocol"}
root=$(cd "$(dirname "$0")/../.." && pwd)
status=0
for target in $targets; do
    corpus=$build/fuzz-corpus/$target
    artifacts=$build/fuzz-artifacts/$target
    mkdir -p "$corpus" "$artifacts"
    cp "$root/tests/fuzz/corpus/$target"/* "$corpus"/
    log=$build/fuzz-artifacts/$target.log
    # -rss_limit_mb and -malloc_limit_mb catch unbounded growth (a declared size believed).
    if nice -n 19 "$build/tests/$target" -max_total_time="$seconds" -max_len=65536 \
        -rss_limit_mb=1024 -malloc_limit_mb=512 -timeout=10 -print_final_stats=1 \
        -artifact_prefix="$artifacts/" "$corpus" > "$log" 2>&1; then
        result=ok
    else
        result="FINDING (see $log and $artifacts)"
        status=1
    fi
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
    echo "$target: ${runs:-?} executions in ${seconds} s: $result"
done
exit $status
