#!/usr/bin/env bash
# Installs what is missing (Debian bookworm packages), then configures and builds ZooVolume in
# ./build. Idempotent: with everything present it only runs an incremental build.
set -euo pipefail
cd "$(dirname "$0")/../.."

source Module/Scripts/install-missing.sh
zoo_install_missing cmake ninja-build g++ libvtk9-dev python3-vtk9 vtk9 libosmesa6-dev \
  libopenexr-dev libtet1.5-dev tetgen xvfb xauth

build_type=${ZOO_BUILD_TYPE:-Release}
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type"
fi
cmake --build build -j "$(nproc)"
