#!/bin/sh
# Runs each libFuzzer target for SECONDS (one at a time, at low priority), a decoder's seeded
# from the captures under tests/data (synthetic/ and hardware/), a file reader's or the
# server's from tests/fuzz/corpus/TARGET; prints each target's executions and any finding.
# Usage: tests/fuzz/run_fuzz.sh BUILD_DIR SECONDS [TARGET...]
set -eu
build=$1
seconds=$2
shift 2
targets=${*:-"fuzz_cyberglove fuzz_dg5 fuzz_dg16 fuzz_flock fuzz_fastrak fuzz_ultra fuzz_polhemus fuzz_trakstar fuzz_scene_file fuzz_hand_file fuzz_calibration_file fuzz_config fuzz_recording fuzz_protocol fuzz_tls fuzz_web"}
root=$(cd "$(dirname "$0")/../.." && pwd)
status=0
for target in $targets; do
    case $target in
        fuzz_cyberglove) kind=cyberglove ;;
        fuzz_dg5) kind=5dt/5 ;;
        fuzz_dg16) kind=5dt/16 ;;
        fuzz_flock) kind=flock ;;
        fuzz_fastrak) kind=fastrak ;;
        fuzz_ultra) kind=5dt-usb ;;
        fuzz_polhemus) kind=polhemus ;;
        fuzz_trakstar) kind=trakstar ;;
        fuzz_scene_file | fuzz_hand_file | fuzz_calibration_file | fuzz_config | fuzz_recording | \
            fuzz_protocol | fuzz_tls | fuzz_web) kind= ;;
        *) echo "unknown target $target" >&2; exit 2 ;;
    esac
    corpus=$build/fuzz-corpus/$target
    artifacts=$build/fuzz-artifacts/$target
    mkdir -p "$corpus" "$artifacts"
    if [ -n "$kind" ]; then
        # shellcheck disable=SC2046 # one argument per capture; their names have no spaces
        "$build/tests/fuzz/handd_fuzz_corpus" "$kind" "$corpus" \
            $(find "$root/tests/data" -name '*.cap' | sort) > /dev/null
        max_len=8192 malloc_mb=256
    else
        cp "$root/tests/fuzz/corpus/$target"/* "$corpus"/
        max_len=65536 malloc_mb=512 # a whole file or session, readers that allocate for it
    fi
    log=$build/fuzz-artifacts/$target.log
    # -max_len bounds the inputs; -rss_limit_mb and -malloc_limit_mb catch unbounded growth.
    if nice -n 19 "$build/tests/fuzz/$target" -max_total_time="$seconds" -max_len=$max_len \
        -rss_limit_mb=1024 -malloc_limit_mb=$malloc_mb -timeout=10 -print_final_stats=1 \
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
