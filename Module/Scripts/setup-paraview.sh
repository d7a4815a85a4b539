#!/usr/bin/env bash
# The ParaView plugin (Module/ParaViewPlugin): installs what is missing of Debian's ParaView 5.11
# (paraview and paraview-dev coexist with VTK 9.1's libvtk9-dev), unpacks python3-paraview --
# which conflicts with python3-vtk9 and is therefore never installed -- into
# build-paraview/python3-paraview (pvbatch's Python modules and the wrapping hierarchy files),
# then configures and builds the plugin in ./build-paraview. Run after setup.sh (the plugin's
# tests compare with build/bin/zoo-render). Idempotent.
set -euo pipefail
cd "$(dirname "$0")/../.."

source Module/Scripts/install-missing.sh
zoo_install_missing paraview paraview-dev openmpi-bin xvfb xauth

root=build-paraview/python3-paraview
if [ ! -f "$root/usr/lib/python3/dist-packages/paraview/simple.py" ]; then
  version=$(dpkg-query -W -f='${Version}' paraview)
  echo "zoovolume: unpacking python3-paraview $version into $root (not installed)"
  download=$(mktemp -d)
  chmod 755 "$download"
  # apt-get download needs the package lists; refresh them once if it cannot find the package.
  if ! (cd "$download" && apt-get download -q "python3-paraview=$version"); then
    "${sudo_cmd[@]}" apt-get update -q
    (cd "$download" && apt-get download -q "python3-paraview=$version")
  fi
  mkdir -p "$root"
  dpkg -x "$download"/python3-paraview_*.deb "$root"
  rm -rf "$download"
fi

build_type=${ZOO_BUILD_TYPE:-Release}
if [ ! -f build-paraview/build.ninja ]; then
  cmake -S Module/ParaViewPlugin -B build-paraview -G Ninja -DCMAKE_BUILD_TYPE="$build_type" \
    -DZOO_RENDER_EXECUTABLE="$PWD/build/bin/zoo-render"
fi
cmake --build build-paraview -j "$(nproc)"
