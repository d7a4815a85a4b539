#!/usr/bin/env bash
# Installs what is missing (Debian bookworm packages), then configures and builds ZooVolume in
# ./build. Idempotent: with everything present it only runs an incremental build.
set -euo pipefail
cd "$(dirname "$0")/../.."

packages=(cmake ninja-build g++ libvtk9-dev python3-vtk9 vtk9 libosmesa6-dev libopenexr-dev
  libtet1.5-dev tetgen xvfb xauth)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "zoovolume: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
fi

build_type=${ZOO_BUILD_TYPE:-Release}
if [ ! -f build/build.ninja ]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE="$build_type"
fi
cmake --build build -j "$(nproc)"
