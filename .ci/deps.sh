#!/usr/bin/env bash
# Installs the Debian 12 packages libsph needs to build, test and view its outputs.
# Installs only what is missing; needs root (or sudo) when something is missing.
# clang and its runtime (libclang-rt-14-dev: libFuzzer) build the fuzz targets (tests/fuzz).
#
# MPICH (libmpich-dev, libhdf5-mpich-dev) is installed next to Open MPI for the test that
# builds against it (mpi.mpich_*), selected explicitly there: Open MPI stays the system's
# default MPI. Should installing a package move one of the MPI or HDF5 alternatives
# (mpicc, mpirun, h5pcc, hdf5.pc), the alternative is set back to what it was.
set -euo pipefail
pkgs=(build-essential cmake ninja-build pkg-config
      libhdf5-dev libhdf5-openmpi-dev hdf5-tools libgsl-dev libyaml-dev libxxhash-dev libadmesh-dev
      libgtest-dev googletest
      libopenmpi-dev openmpi-bin
      libmpich-dev mpich libhdf5-mpich-dev
      paraview python3-paraview xvfb xauth
      python3-numpy python3-h5py python3-matplotlib python3-xxhash python3-yaml
      clang libclang-rt-14-dev)
missing=()
for p in "${pkgs[@]}"; do
  # The status captured first: grep -q reading a pipe under pipefail fails when grep closes it
  # before the writer is done (SIGPIPE).
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  case "$status" in
  *"install ok installed"*) ;;
  *) missing+=("$p") ;;
  esac
done
alt_groups=(mpi mpirun mpi-x86_64-linux-gnu h5pcc hdf5.pc)
alt_value() { update-alternatives --query "$1" 2>/dev/null | sed -n 's/^Value: //p'; }
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  declare -A before=()
  for g in "${alt_groups[@]}"; do before[$g]=$(alt_value "$g"); done
  echo "installing: ${missing[*]}" >&2
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  for g in "${alt_groups[@]}"; do
    now=$(alt_value "$g")
    if [ -n "${before[$g]}" ] && [ "$now" != "${before[$g]}" ]; then
      echo "alternative $g moved to $now; setting it back to ${before[$g]}" >&2
      $SUDO update-alternatives --set "$g" "${before[$g]}"
    fi
  done
fi
