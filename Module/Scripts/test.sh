#!/usr/bin/env bash
# The test job: set up, build, run the whole suite (no X server is needed; the tests that need
# one -- the ParaView plugin's, and one smoke test -- start their own Xvfb through xvfb-run).
# ZOO_WITH_PARAVIEW=0 skips the ParaView plugin (its packages, build and tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
bash Module/Scripts/setup.sh
if [ "${ZOO_WITH_PARAVIEW:-1}" != 0 ]; then
  bash Module/Scripts/setup-paraview.sh
fi
(cd build && env -u DISPLAY ctest --output-on-failure -j "$(nproc)" "$@")
if [ "${ZOO_WITH_PARAVIEW:-1}" != 0 ]; then
  # One private Xvfb for the whole plugin suite (Debian's ParaView is X-only), with -noreset: an
  # Xvfb that resets when its last client leaves refuses the next one meanwhile ("bad X server
  # connection"; see Module/ParaViewPlugin/Testing/zoo_with_display.sh). No test is retried.
  (cd build-paraview && env -u DISPLAY xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" \
    ctest --output-on-failure "$@")
fi
