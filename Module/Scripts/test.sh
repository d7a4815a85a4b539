#!/usr/bin/env bash
# The test job: set up, build, run the whole suite (no X server is needed; one smoke test starts
# its own Xvfb through xvfb-run).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash Module/Scripts/setup.sh
cd build
env -u DISPLAY ctest --output-on-failure -j "$(nproc)" "$@"
