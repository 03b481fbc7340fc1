#!/usr/bin/env bash
# Runs the libFuzzer targets: tests/fuzz/run_fuzz.sh SECONDS [--build-dir DIR]
# Without --build-dir: configures and builds the fuzz tree build-fuzz/ (clang,
# -DSPH_BUILD_FUZZ=ON, serial, no MPI) next to the sources. Seeds the corpora (the shipped
# and the malformed scenes; the snapshots of two short 2D runs, whole for fuzz_snapshot and
# after their user block for fuzz_snapshot_sealed), runs the three targets at once
# for SECONDS each (-max_total_time, -rss_limit_mb), prints executions, exec/s, coverage
# (cov: and ft:) and findings (crash-*, leak-*, timeout-*, oom-* files) and exits 1 on any
# finding. The corpora and findings stay in BUILD/fuzz_work/.
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
secs=${1:?usage: run_fuzz.sh SECONDS [--build-dir DIR]}
[ "$secs" -gt 0 ] || { echo "SECONDS must be > 0" >&2; exit 2; }
build=""
if [ "${2:-}" = "--build-dir" ]; then
  build=${3:?--build-dir DIR}
else
  build=$src/build-fuzz
  cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSPH_BUILD_FUZZ=ON \
    -DSPH_WITH_MPI=OFF -DSPH_WITH_OPENMP=OFF -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j2 --target fuzz_scene fuzz_snapshot fuzz_snapshot_sealed sph_driver >/dev/null
work=$build/fuzz_work
mkdir -p "$work/seeds_scene" "$work/seeds_snapshot" "$work/seeds_snapshot_sealed" \
  "$work/corpus_scene" "$work/corpus_snapshot" "$work/corpus_snapshot_sealed" "$work/findings"
cp "$src"/drivers/scenes/*.yaml "$src"/tests/bad_scenes/*.yaml "$work/seeds_scene/"
if [ -z "$(ls "$work/seeds_snapshot")" ]; then
  # Small snapshots: a coarse block_in_box with each integrator family's restart state.
  for run in "euler|" "leapfrog|--set integrator.name=leapfrog"; do
    name=${run%%|*}
    rm -rf "$work/run_$name"
    # shellcheck disable=SC2086
    ASAN_OPTIONS=detect_leaks=0 "$build/drivers/sph" run "$src/drivers/scenes/block_in_box.yaml" \
      --out "$work/run_$name" --steps 2 --snapshot-every 1 --quiet \
      --set fluid.spacing=0.15 --set fluid.mass=28.125 ${run#*|} >/dev/null
    for f in "$work/run_$name"/*.h5; do
      cp "$f" "$work/seeds_snapshot/${name}_$(basename "$f")"
      # the sealed target's input is the file after its 512-byte user block
      tail -c +513 "$f" > "$work/seeds_snapshot_sealed/${name}_$(basename "$f")"
    done
  done
fi
# The snapshot target in fork mode, going on after a crash, a timeout or an out-of-memory:
# HDF5 1.10's own reader faults or spins on some corrupt metadata (docs/RESULTS.md,
# Fuzzing); every finding is replayed below and one inside HDF5 is reported apart.
rm -f "$work/findings/"*
# A huge allocation fails (NULL) as it would outside ASan: the code under test handles it.
export ASAN_OPTIONS=${ASAN_OPTIONS:-allocator_may_return_null=1}
for t in scene snapshot snapshot_sealed; do
  extra=""
  [ "$t" != scene ] && extra="-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1"
  # shellcheck disable=SC2086
  ( cd "$work" && "$build/tests/fuzz/fuzz_$t" -max_total_time="$secs" -rss_limit_mb=2048 \
      -timeout=10 -print_final_stats=1 -artifact_prefix="$work/findings/$t-" $extra \
      "$work/corpus_$t" "$work/seeds_$t" >"$work/fuzz_$t.log" 2>&1 ) &
done
wait || true
status=0
for t in scene snapshot snapshot_sealed; do
  log=$work/fuzz_$t.log
  last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)
  [ -n "$runs" ] || runs=$(grep -oE '^#[0-9]+' <<<"$last" | tr -d '#' || true)
  # (fork mode prints no final stats: the rate over the whole run)
  [ -n "$rate" ] || { [ -n "$runs" ] && rate=$(( runs / secs )); } || true
  cov=$(grep -oE 'cov: [0-9]+' <<<"$last" | awk '{print $2}' || true)
  ft=$(grep -oE 'ft: [0-9]+' <<<"$last" | awk '{print $2}' || true)
  corp=$(grep -oE 'corp: [0-9]+(/[0-9]+[a-zA-Z]*)?' <<<"$last" | awk '{print $2}' || true)
  echo "fuzz_$t: ${secs} s, executions ${runs:-?}, exec/s ${rate:-?}, cov ${cov:-?}, ft ${ft:-?}, corpus ${corp:-?}"
  found=""
  for f in "$work/findings/$t"-crash-* "$work/findings/$t"-leak-* "$work/findings/$t"-oom-* \
           "$work/findings/$t"-timeout-*; do
    [ -e "$f" ] || continue
    # A finding whose replay faults or spins inside HDF5 itself is HDF5's (docs/RESULTS.md,
    # Fuzzing): listed, not counted.
    # (-malloc_limit_mb: an out-of-memory replayed shows the allocation's stack)
    replay=$(cd "$work" && "$build/tests/fuzz/fuzz_$t" -timeout=3 -malloc_limit_mb=1024 "$f" 2>&1 ||
             true)
    # (HDF5's frame on top, or under the allocator or libc's memory functions; any frame of a
    # hang.)
    case "$f" in
    *-timeout-*) inside=$(grep -m1 -E '^ +#[0-9]+ .*libhdf5' <<<"$replay" || true) ;;
    *) inside=$(grep -E '^ +#[0-9]+ ' <<<"$replay" |
                grep -v -E ' in (__interceptor_|__asan|__sanitizer|fuzzer::|operator new|__memcpy|__memmove|malloc|calloc|realloc|mem|str)' |
                head -n 1 | grep -E 'libhdf5' || true) ;;
    esac
    if [ -n "$inside" ]; then
      echo "fuzz_$t: in HDF5 (not ours): $(basename "$f"): $(sed -E 's/^ +//; s/ \(BuildId.*//' <<<"$inside")"
      continue
    fi
    # A leak seen across inputs in one process may not come back alone: listed, not counted.
    if ! grep -q -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error' <<<"$replay"; then
      echo "fuzz_$t: does not reproduce alone: $(basename "$f")"
      continue
    fi
    found+="$f"$'\n'
  done
  if [ -n "$found" ]; then
    echo "fuzz_$t: findings (log $log):"
    sed '/^$/d; s/^/  /' <<<"$found"
    grep -m1 -A12 -E '^==[0-9]+==ERROR|runtime error|ERROR: libFuzzer' "$log" | sed 's/^/  /' || true
    status=1
  else
    echo "fuzz_$t: no findings"
  fi
done
rm -f "$work"/sph_fuzz_snapshot_*.h5 # the inputs of crashed processes
exit $status
