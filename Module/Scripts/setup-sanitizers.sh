#!/usr/bin/env bash
# The second configuration of the test job: installs what is missing of Debian's Clang and its
# libFuzzer runtime, then configures and builds ZooVolume in ./build-asan with Clang,
# AddressSanitizer + UndefinedBehaviorSanitizer (ZOO_ENABLE_SANITIZERS) and the libFuzzer
# harnesses (ZOO_ENABLE_FUZZING), without the Python package (see CMakeLists.txt). Run after
# setup.sh. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/../.."

# llvm-14 for llvm-symbolizer-14 (reports with function names; clang only recommends it).
source Module/Scripts/install-missing.sh
zoo_install_missing clang libclang-rt-14-dev llvm-14

if [ ! -f build-asan/build.ninja ]; then
  CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DZOO_ENABLE_SANITIZERS=ON -DZOO_ENABLE_FUZZING=ON -DZOO_WRAP_PYTHON=OFF
fi
cmake --build build-asan -j "$(nproc)"
