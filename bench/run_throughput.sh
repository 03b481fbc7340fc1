#!/bin/sh
# Runs the throughput benchmark from an existing build and charts it. Builds nothing.
# usage: bench/run_throughput.sh BUILD_DIR OUT_DIR [bench_throughput options...]
# Runs both schemes in both dimensions (graphics and wcsph, 3D on dam_break_3d_large, 2D on
# dam_break_2d / dam_break_2d_wcsph at 0.25 mm, about 100k particles each), and writes
# OUT_DIR/bench_throughput.txt (the printed figures), .csv (every run's rows, one header),
# .png (stage times and throughput) and bench_roofline.png (the passes on the core's roofs).
set -eu
if [ $# -lt 2 ]; then
    echo "usage: $0 BUILD_DIR OUT_DIR [bench_throughput options...]" >&2
    exit 2
fi
build=$1
out=$2
shift 2
here=$(cd "$(dirname "$0")" && pwd)
scenes=$(cd "$here/.." && pwd)/drivers/scenes
exe=$build/bench/bench_throughput
if [ ! -x "$exe" ]; then
    echo "$0: $exe not found; build the target bench_throughput first" >&2
    exit 2
fi
mkdir -p "$out"
rm -f "$out/bench_throughput.csv" "$out/bench_throughput.txt"
rc=0
# One run per scheme and dimension; options given on the command line come last and so
# override these.
for run in "graphics $scenes/dam_break_3d_large.yaml 0" \
           "wcsph $scenes/dam_break_3d_large.yaml 0" \
           "graphics $scenes/dam_break_2d.yaml 0.00025" \
           "wcsph $scenes/dam_break_2d_wcsph.yaml 0.00025"; do
    set -- $run "$@"
    scheme=$1 scene=$2 spacing=$3
    shift 3
    part=$out/.bench_throughput_part.csv
    rm -f "$part"
    sp=""
    [ "$spacing" = 0 ] || sp="--spacing $spacing"
    rcfile=$out/.bench_throughput.rc
    # shellcheck disable=SC2086
    { r=0; "$exe" --scheme "$scheme" --scene "$scene" $sp --csv "$part" "$@" || r=$?;
      echo "$r" >"$rcfile"; } | tee -a "$out/bench_throughput.txt"
    [ "$(cat "$rcfile")" = 0 ] || rc=1
    rm -f "$rcfile"
    if [ -s "$part" ]; then
        if [ -s "$out/bench_throughput.csv" ]; then
            tail -n +2 "$part" >>"$out/bench_throughput.csv"
        else
            cat "$part" >"$out/bench_throughput.csv"
        fi
    fi
    rm -f "$part"
done
# A MISS or a determinism failure still leaves a CSV worth charting; a failed run may not.
if [ -s "$out/bench_throughput.csv" ]; then
    /usr/bin/python3 "$here/throughput_plot.py" "$out/bench_throughput.csv" \
        "$out/bench_throughput.png" --roofline "$out/bench_roofline.png" || rc=1
fi
exit "$rc"
