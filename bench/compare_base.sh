#!/bin/sh
# compare_base.sh - does the base frame (one isovalue, diffuse headlight,
# everything else off) cost what it cost before the effects?
#
# Builds the library of the parent of the commit "Effects on demand ..." (the
# library before the issue) into a temporary directory, then runs ONE binary,
# build/bench/isocast-bench-base (compiled against the current header, using
# only API that existed before), alternately against the old and the current
# libisocast.so.0 through LD_LIBRARY_PATH: rounds old,new,new,old,old,new,...
# (interleaved, the order swapped every round so that a drift in the machine's
# load cancels).  Each run times every dataset x mode after one warm-up frame;
# the medians over all runs of each library give the ratio new/old, of the
# frame time and of the process's CPU time per frame.
# The current library is the one in build/ (rebuilt first with ninja).
#
# With --instructions it also counts the instructions of one frame of each
# dataset x mode with both libraries (valgrind --tool=cachegrind, 1 thread:
# the frame count 2 minus the frame count 1), which a shared machine's load
# does not disturb (about 6 minutes more).
#
# Usage: bench/compare_base.sh [--rounds R] [--frames F] [--size N] [--image N]
#                              [--threads T] [--base REV] [--instructions] [--keep]
# The report (markdown) goes to stdout, progress to stderr; e.g.
#   bench/compare_base.sh > docs/bench/effects_base.md
# Needs git, meson, ninja and a C compiler; no network.
set -eu

rounds=6 frames=3 size=256 image=1024 threads=2 base_rev= keep=0 instr=0
while [ $# -gt 0 ]; do
    case $1 in
        --rounds) rounds=$2; shift 2 ;;
        --frames) frames=$2; shift 2 ;;
        --size) size=$2; shift 2 ;;
        --image) image=$2; shift 2 ;;
        --threads) threads=$2; shift 2 ;;
        --base) base_rev=$2; shift 2 ;;
        --keep) keep=1; shift ;;
        --instructions) instr=1; shift ;;
        -h|--help) sed -n '2,25p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "compare_base.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done

root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
say() { echo "compare_base.sh: $*" >&2; }

# ---- the two libraries -------------------------------------------------------
if [ -z "$base_rev" ]; then
    fx=$(git log --format=%H --grep='^Effects on demand' -n 1)
    [ -n "$fx" ] || { say "no commit 'Effects on demand ...' in the history; pass --base REV"; exit 1; }
    base_rev=$(git rev-parse "$fx^")
    base_why="the parent of $(git log -1 --format=%h "$fx"), \"$(git log -1 --format=%s "$fx" | cut -c1-40)...\""
else
    base_rev=$(git rev-parse "$base_rev")
    base_why="given with --base"
fi

tmp=$(mktemp -d /tmp/isocast-compare-base.XXXXXX)
cleanup() { if [ "$keep" = 1 ]; then say "kept $tmp"; else rm -rf "$tmp"; fi; }
trap cleanup EXIT INT TERM

say "building the library at $(git rev-parse --short "$base_rev") into $tmp/old ..."
mkdir -p "$tmp/src"
git archive "$base_rev" | tar -x -C "$tmp/src"
# the same build type and flags as build/ (release, NDEBUG), library only
meson setup "$tmp/old" "$tmp/src" --buildtype=release -Db_ndebug=if-release \
    -Dtests=disabled -Dexamples=false -Dbench=false >"$tmp/setup.log" 2>&1 ||
    { cat "$tmp/setup.log" >&2; exit 1; }
ninja -C "$tmp/old" >"$tmp/build-old.log" 2>&1 || { cat "$tmp/build-old.log" >&2; exit 1; }

say "bringing build/ up to date (library and isocast-bench-base) ..."
[ -f build/build.ninja ] || { say "no build/: run 'meson setup build' first"; exit 1; }
ninja -C build libisocast.so.0.1.0 bench/isocast-bench-base >"$tmp/build-new.log" 2>&1 ||
    { cat "$tmp/build-new.log" >&2; exit 1; }

old_dir=$tmp/old new_dir=$root/build bin=$root/build/bench/isocast-bench-base
for d in "$old_dir" "$new_dir"; do
    [ -e "$d/libisocast.so.0" ] || { say "no $d/libisocast.so.0"; exit 1; }
done

# ---- the runs ------------------------------------------------------------------
load_before=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")
say "writing the volumes ($size^3) ..."
mkdir -p "$tmp/data"
LD_LIBRARY_PATH=$new_dir "$bin" --prepare "$tmp/data" --size "$size"

out=$tmp/runs.tsv
: >"$out"
run_one() {   # label dir
    LD_LIBRARY_PATH=$2 "$bin" --data "$tmp/data" --size "$size" --image "$image" --threads "$threads" \
        --frames "$frames" --label "$1" >"$tmp/run.tsv"
    loaded=$(awk -F'\t' '$1 == "library" { print $2 }' "$tmp/run.tsv")
    case $loaded in
        "$2"/*) ;;
        *) say "the $1 run loaded '$loaded', not a library in $2"; exit 1 ;;
    esac
    cat "$tmp/run.tsv" >>"$out"
}
r=1
while [ "$r" -le "$rounds" ]; do
    if [ $((r % 2)) = 1 ]; then order="old new"; else order="new old"; fi
    for lib in $order; do
        say "round $r/$rounds: $lib"
        if [ "$lib" = old ]; then run_one old "$old_dir"; else run_one new "$new_dir"; fi
    done
    r=$((r + 1))
done
load_after=$(cut -d' ' -f1-3 /proc/loadavg 2>/dev/null || echo "?")

# instructions per frame: (2 timed frames) - (1 timed frame), under cachegrind
icount() {   # dir dataset mode frames
    LD_LIBRARY_PATH=$1 valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
        "$bin" --data "$tmp/data" --size "$size" --image "$image" --threads 1 --only "$2" --mode "$3" \
        --frames "$4" --label count 2>&1 >/dev/null | awk '/I *refs:/ { gsub(",", "", $NF); print $NF }'
}
if [ "$instr" = 1 ]; then
    command -v valgrind >/dev/null 2>&1 || { say "--instructions needs valgrind"; exit 1; }
    : >"$tmp/instr.tsv"
    for ds in ct turbulence; do
        for mode in standard hybrid; do
            for lib in old new; do
                if [ "$lib" = old ]; then d=$old_dir; else d=$new_dir; fi
                say "counting instructions: $lib $ds $mode ..."
                a=$(icount "$d" "$ds" "$mode" 1)
                b=$(icount "$d" "$ds" "$mode" 2)
                echo "$lib	$ds	$mode	$((b - a))" >>"$tmp/instr.tsv"
            done
        done
    done
fi

# ---- the report -----------------------------------------------------------------
cpu=$(awk -F': *' '/^model name/ { print $2; exit }' /proc/cpuinfo 2>/dev/null || echo unknown)
head_rev=$(git rev-parse --short HEAD)
dirty=$(git status --porcelain -- src include meson.build | head -n 1)
[ -n "$dirty" ] && head_rev="$head_rev + uncommitted changes in src/ or include/"

# medians (and min, max, count) per metric, library, dataset, mode: sorted
# numerically, then the middle of each group.  Metric "wall": time_total_ms;
# "cpu": the process's CPU time over the frame (all threads).
medians() {   # column metric
    awk -F'\t' -v c="$1" -v w="$2" '$1 == "sample" { print w "\t" $2 "\t" $3 "\t" $4 "\t" $c }' "$out" |
        sort -t "$(printf '\t')" -k2,2 -k3,3 -k4,4 -k5,5g |
        awk -F'\t' '
            function flush() { if (n) { m = (n % 2) ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2;
                                        printf "%s\t%.3f\t%.3f\t%.3f\t%d\n", key, m, v[1], v[n], n } }
            { k = $1 "\t" $2 "\t" $3 "\t" $4; if (k != key) { flush(); key = k; n = 0 } v[++n] = $5 }
            END { flush() }'
}
{ medians 6 wall; medians 7 cpu; } >"$tmp/medians.tsv"
# one metric's row: median, min, max of a library
stat() {   # metric lib dataset mode
    awk -F'\t' -v w="$1" -v l="$2" -v d="$3" -v m="$4" '$1 == w && $2 == l && $3 == d && $4 == m { print $5 "\t" $6 "\t" $7 }' \
        "$tmp/medians.tsv"
}

cat <<EOF
# The base frame before and after the effects

- command: \`bench/compare_base.sh --rounds $rounds --frames $frames --size $size --image $image --threads $threads$([ "$instr" = 1 ] && echo ' --instructions' || :)\`
- old: libisocast at $(git rev-parse --short "$base_rev") ($base_why), built with meson --buildtype=release in a temporary directory
- new: build/libisocast.so.0 of the working tree at $head_rev
- one binary, build/bench/isocast-bench-base, compiled against the current header and using only the
  API that existed before the effects, run against each library through LD_LIBRARY_PATH; $rounds rounds
  per library, alternating (old,new / new,old / ...); each run renders every dataset x mode once to warm
  up and then $frames timed frames; ms is the median over all timed frames of a library ($((rounds * frames)) each)
  of time_total_ms (render() to DONE); CPU ms: of the process's CPU time over the frame, all threads
- scene: one isovalue, diffuse headlight, channels colour + depth, ${image}x${image}, $threads threads;
  ct: the head phantom (bench/phantom.c, uint16) ${size}^3 at isovalue 500, view 72/-110/1.3;
  turbulence: ISOCAST_GEN_TURBULENCE ${size}^3 at 127.5, view 60/30/1 (as isocast-bench-effects)
- machine: $cpu; $(getconf _NPROCESSORS_ONLN 2>/dev/null || echo '?') online CPUs; $(uname -sr);
  $(date -u +%Y-%m-%dT%H:%M:%SZ); load average (1/5/15 min) before: $load_before, after: $load_after

| dataset    | mode     | old ms | new ms | new/old | old min..max | new min..max | old CPU ms | new CPU ms | CPU new/old | same pixels |
| ---------- | -------- | -----: | -----: | ------: | -----------: | -----------: | ---------: | ---------: | ----------: | ----------- |
EOF
worst=0 worst_cpu=0
for ds in ct turbulence; do
    for mode in standard hybrid; do
        ho=$(awk -F'\t' -v d="$ds" -v m="$mode" '$1 == "frame" && $2 == "old" && $3 == d && $4 == m { print $5 "/" $6 }' "$out" | sort -u)
        hn=$(awk -F'\t' -v d="$ds" -v m="$mode" '$1 == "frame" && $2 == "new" && $3 == d && $4 == m { print $5 "/" $6 }' "$out" | sort -u)
        if [ "$ho" = "$hn" ] && [ "$(echo "$ho" | wc -l)" = 1 ]; then same=yes; else same="NO ($ho vs $hn)"; fi
        row="$(stat wall old "$ds" "$mode")	$(stat wall new "$ds" "$mode")	$(stat cpu old "$ds" "$mode")	$(stat cpu new "$ds" "$mode")"
        echo "$row" | awk -F'\t' -v d="$ds" -v m="$mode" -v s="$same" '{
            printf "| %-10s | %-8s | %6.1f | %6.1f | %7.3f | %12s | %12s | %10.1f | %10.1f | %11.3f | %-11s |\n",
                   d, m, $1, $4, $4 / $1, sprintf("%.1f..%.1f", $2, $3), sprintf("%.1f..%.1f", $5, $6),
                   $7, $10, $10 / $7, s }'
        worst=$(echo "$row	$worst" | awk -F'\t' '{ r = $4 / $1; print (r > $13) ? r : $13 }')
        worst_cpu=$(echo "$row	$worst_cpu" | awk -F'\t' '{ r = $10 / $7; print (r > $13) ? r : $13 }')
    done
done
geomean() {   # metric
    awk -F'\t' -v w="$1" '$1 == w && $2 == "old" { o[$3 $4] = $5 } $1 == w && $2 == "new" { n[$3 $4] = $5 }
        END { s = 0; c = 0; for (k in o) if (k in n) { s += log(n[k] / o[k]); c++ } printf "%.3f", exp(s / c) }' \
        "$tmp/medians.tsv"
}
geo=$(geomean wall) geo_cpu=$(geomean cpu)
met=$(echo "$worst" | awk '{ print ($1 <= 1.01) ? "met" : "NOT met" }')
met_cpu=$(echo "$worst_cpu" | awk '{ print ($1 <= 1.01) ? "met" : "NOT met" }')
cat <<EOF

new/old of the medians: wall time geometric mean $geo, largest $(printf '%.3f' "$worst");
CPU time geometric mean $geo_cpu, largest $(printf '%.3f' "$worst_cpu").
Target (the base frame costs no more than before): new/old <= 1.01 in every row:
wall time **$met**, CPU time **$met_cpu**.  On a shared machine the CPU time (which leaves out the
time a frame waits for a CPU) is the steadier of the two.  "same pixels": the colour and depth of the
last frame hash to the same value with both libraries.
EOF
if [ "$instr" = 1 ]; then
    cat <<EOF

## Instructions per frame (valgrind --tool=cachegrind, 1 thread)

Counted with each library: (warm-up + 2 frames) minus (warm-up + 1 frame), so setup and the index build
cancel; the load of a shared machine does not change these counts.

| dataset    | mode     | old instructions | new instructions | new/old |
| ---------- | -------- | ---------------: | ---------------: | ------: |
EOF
    for ds in ct turbulence; do
        for mode in standard hybrid; do
            awk -F'\t' -v d="$ds" -v m="$mode" '$2 == d && $3 == m { v[$1] = $4 }
                END { printf "| %-10s | %-8s | %16.0f | %16.0f | %7.4f |\n", d, m, v["old"], v["new"], v["new"] / v["old"] }' \
                "$tmp/instr.tsv"
        done
    done
fi
