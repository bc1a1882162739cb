#!/usr/bin/env bash
# Installs the Debian 12 packages brt builds with, if any is missing. Run as root.
set -euo pipefail

PACKAGES=(
  cmake g++ make ccache pkg-config
  libeigen3-dev libceres-dev libspectra-dev
  # OIIO's CMake config requires OpenCV's core and the OIIO command-line tools
  libopenimageio-dev libopencv-core-dev openimageio-tools
  flatbuffers-compiler libflatbuffers-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev zlib1g-dev
  # ray tracing, meso-structure level sets and meshes
  libembree-dev libopenvdb-dev libboost-iostreams-dev libtinyobjloader-dev
  # meshes in glTF, FBX, STL and COLLADA
  libassimp-dev
  # Loop subdivision of macro meshes; spherical triangulation of direction sets
  libosd-dev libqhull-dev
  libgtest-dev libbenchmark-dev
  # brt-compress-mpi: the transfer on the processes of an MPI job, and its tests
  openmpi-bin libopenmpi-dev
  # brt-view: its window and controls, and its headless tests (Xvfb, Mesa's software OpenGL)
  libglfw3-dev libimgui-dev libopengl-dev libgl-dev xvfb xauth libgl1-mesa-dri
  # brt-report: its plots, its config schema check, reading images (OIIO's Python module),
  # the grids' captions, and the test that opens index.html
  python3 python3-matplotlib python3-jsonschema python3-openimageio fonts-dejavu-core chromium
  # pip install ./report (an environment with the system's packages, nothing fetched)
  python3-pip python3-venv python3-setuptools
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
