#!/usr/bin/env bash
# Configures and builds libsph against MPICH and its HDF5, both selected explicitly, next to
# the system's default MPI (Open MPI on Debian):
#   mpich_build.sh SOURCE_DIR BUILD_DIR MPICC HDF5_ROOT
# then checks that the library links MPICH and MPICH's parallel HDF5, and no Open MPI.
set -euo pipefail
src="$1"; build="$2"; mpicc="$3"; hdf5_root="$4"
fail() { echo "FAIL: $*" >&2; exit 1; }
[ -x "$mpicc" ] || fail "$mpicc not found: install libmpich-dev (bash .ci/deps.sh)"
[ -d "$hdf5_root" ] || fail "$hdf5_root not found: install libhdf5-mpich-dev (bash .ci/deps.sh)"
rm -rf "$build"
cmake -S "$src" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSPH_WITH_MPI=ON \
    -DSPH_BUILD_TESTS=OFF -DSPH_BUILD_BENCH=OFF \
    -DMPI_C_COMPILER="$mpicc" -DHDF5_ROOT="$hdf5_root" > "$build.log" 2>&1 ||
    { tail -30 "$build.log" >&2; fail "configure"; }
grep "^-- HDF5: " "$build.log" || true
grep -q "parallel: ON" "$build.log" || fail "the MPICH build did not choose a parallel HDF5 (see $build.log)"
cmake --build "$build" -j 2 >> "$build.log" 2>&1 || { tail -30 "$build.log" >&2; fail "build"; }
# ldd's output captured first: grep -q reading a pipe under pipefail can fail (SIGPIPE).
libs=$(ldd "$build/lib/libsph.so") || fail "ldd"
grep -q "libmpich\.so" <<< "$libs" || fail "libsph.so does not link MPICH: $libs"
grep -q "libhdf5_mpich" <<< "$libs" || fail "libsph.so does not link MPICH's HDF5: $libs"
if grep -q "libmpi\.so" <<< "$libs"; then fail "libsph.so links Open MPI too: $libs"; fi
echo "MPICH build: $(grep -o 'libmpich[^ ]*\|libhdf5_mpich[^ ]*' <<< "$libs" | sort -u | tr '\n' ' ')"
