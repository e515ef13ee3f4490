#!/usr/bin/env bash
# tests/fuzz/run.sh - replays the fuzz corpus and fuzzes for a bounded time.
#
#   run.sh replay HARNESS CORPUS_DIR       every input of CORPUS_DIR once
#   run.sh fuzz BUILD_DIR SECONDS [NAME...]  for each harness (default: all):
#                                          replay its corpus, then fuzz for
#                                          SECONDS under ASan + UBSan
#
# BUILD_DIR is a build configured with CC=clang and -Dfuzz=true.  New inputs
# go to BUILD_DIR/fuzz-work/NAME/corpus (the committed corpus is only read),
# crash inputs to BUILD_DIR/fuzz-work/NAME/; any crash makes the script fail.
# Extra libFuzzer options can be given in FUZZ_ARGS (e.g. FUZZ_ARGS=-jobs=2).
set -uo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

max_len() {
    case "$1" in
        nrrd|raw) echo 8192 ;;
        volume)   echo 4096 ;;
        *)        echo 2048 ;;
    esac
}

extra_opts() {   # harness-specific options
    if [ "$1" = nrrd ]; then echo "-dict=$here/nrrd.dict"; fi
}

replay() {
    local exe="$1" dir="$2"
    local files=()
    while IFS= read -r -d '' f; do files+=("$f"); done < <(find "$dir" -type f -print0 | sort -z)
    if [ "${#files[@]}" -eq 0 ]; then echo "no inputs in $dir" >&2; return 1; fi
    # stdin from /dev/null: no input may block on a terminal
    "$exe" -timeout=20 "${files[@]}" < /dev/null
}

case "${1:-}" in
replay)
    [ $# -eq 3 ] || { echo "usage: $0 replay HARNESS CORPUS_DIR" >&2; exit 2; }
    replay "$2" "$3"
    ;;
fuzz)
    [ $# -ge 3 ] || { echo "usage: $0 fuzz BUILD_DIR SECONDS [NAME...]" >&2; exit 2; }
    build="$(cd "$2" && pwd)"; seconds="$3"; shift 3
    names=("$@")
    [ ${#names[@]} -gt 0 ] || names=(nrrd raw volume settings)
    status=0
    for name in "${names[@]}"; do
        exe="$build/tests/fuzz/fuzz_$name"
        work="$build/fuzz-work/$name"
        mkdir -p "$work/corpus"
        printf '\n---- fuzz_%s: corpus replay ----\n' "$name"
        if ! replay "$exe" "$here/corpus/$name" > "$work/replay.log" 2>&1; then
            tail -n 60 "$work/replay.log"; echo "fuzz_$name: a corpus input fails"; status=1; continue
        fi
        printf -- '---- fuzz_%s: %s s of fuzzing ----\n' "$name" "$seconds"
        # shellcheck disable=SC2046,SC2086
        "$exe" "$work/corpus" "$here/corpus/$name" -max_total_time="$seconds" -timeout=20 \
            -max_len="$(max_len "$name")" $(extra_opts "$name") -print_final_stats=1 \
            -artifact_prefix="$work/" ${FUZZ_ARGS:-} < /dev/null > "$work/fuzz.log" 2>&1
        rc=$?
        grep -E '^(stat::number_of_executed_units|stat::average_exec_per_sec|stat::new_units_added|Done )' \
            "$work/fuzz.log" || true
        if [ $rc -ne 0 ]; then
            tail -n 80 "$work/fuzz.log"
            echo "fuzz_$name: FAILED (exit $rc); inputs: $(ls "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-* 2>/dev/null | tr '\n' ' ')"
            status=1
        fi
    done
    exit $status
    ;;
*)
    sed -n '2,12p' "$0" >&2
    exit 2
    ;;
esac
