#!/usr/bin/env bash
# Installs the Debian 12 packages fracviz builds against. Needs root (or sudo).
# Idempotent: packages already present are left alone.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libgsl-dev nlohmann-json3-dev libcli11-dev catch2
  libvtk9-dev libosmesa6-dev libhdf5-dev hdf5-tools
  # the --movie test decodes the movie with FFmpeg's libraries
  libavformat-dev libavcodec-dev
  # scripts/paraview_open.py --plan and its test: VTK's Python module
  python3-vtk9
  # fracviz-lammps (lammps/): LAMMPS as a library, MPI to run it, the fmt its headers include
  lammps liblammps-dev openmpi-bin libopenmpi-dev libfmt-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

if [ "$(id -u)" -eq 0 ]; then sudo=(); else sudo=(sudo); fi
echo "install-deps: installing ${missing[*]}"
"${sudo[@]}" apt-get update -qq
DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
