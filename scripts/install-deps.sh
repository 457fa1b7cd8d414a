#!/usr/bin/env bash
# Installs every Debian package that floe's build, tests and tools need. Idempotent; run as root
# (or with sudo). LAMMPS (Debian's lammps: `lmp`, with openmpi-bin as its dependency) is needed by
# tests/unit/pd/test_lammps.cpp (floe-pd against peri/pmb, 1 rank) and tools/pd_vs_lammps.py (MPI
# ranks): about 145 MB installed (dpkg Installed-Size of what only these two pull in beyond the
# rest of the list: lammps-data 53 MB, liblammps0 12 MB, Open MPI and its libraries).
# `--bench` is still accepted (it adds nothing now).
# nlohmann-json3-dev: the JSON outputs (interfaces/floe/json.hpp). libfmt-dev: the error and progress messages (fmt::format instead of fixed snprintf buffers). libnanoflann-dev: the k-d tree of the nearest mapping. python3-yaml: tools/study.py; hdf5-tools: h5diff, which the restart tests compare field files with.
# libdeal.ii-dev: floe-fem-dealii, the independent reference FEM (issue 16; tests/unit/fem_dealii):
# about 270 packages, 184 MB to download, ~1 min to install here (deal.II 9.4 with its Trilinos,
# PETSc and SuiteSparse; UMFPACK is the one floe uses).
set -euo pipefail
packages=(
  build-essential cmake pkg-config git procps
  libeigen3-dev libzmq3-dev cppzmq-dev libhdf5-dev libcxxopts-dev catch2 libyaml-cpp-dev nlohmann-json3-dev libfmt-dev libnanoflann-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-yaml
  hdf5-tools lammps openmpi-bin
  libdeal.ii-dev
)
if [[ $(id -u) -ne 0 ]]; then
  echo "install-deps.sh: run as root (sudo $0 $*)" >&2
  exit 1
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if (( ${#missing[@]} )); then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps.sh: all ${#packages[@]} packages present"
