#!/usr/bin/env bash
# The test job: set up, build, run the whole suite (no X server is needed; the tests that need
# one -- the ParaView plugin's, and two smoke tests -- start their own Xvfb through xvfb-run).
# ZOO_WITH_PARAVIEW=0 skips the ParaView plugin (its packages, build and tests);
# ZOO_WITH_SANITIZERS=0 skips the second configuration (build-asan: Clang with AddressSanitizer,
# UndefinedBehaviorSanitizer and the libFuzzer harnesses, each run for ZOO_FUZZ_SECONDS, 60).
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
if [ "${ZOO_WITH_SANITIZERS:-1}" != 0 ]; then
  # The C++ and program tests again, under the sanitizers (the Python package is not built
  # there), then each fuzz harness for ZOO_FUZZ_SECONDS. Leaks inside Mesa are suppressed
  # (Testing/Sanitizers/environment.sh, lsan.supp); any other leak, memory error or undefined
  # behaviour fails.
  bash Module/Scripts/setup-sanitizers.sh
  cmake -S . -B build-asan -DZOO_FUZZ_SECONDS="${ZOO_FUZZ_SECONDS:-60}" >/dev/null
  (source Testing/Sanitizers/environment.sh && cd build-asan &&
    env -u DISPLAY ctest --output-on-failure -j "$(nproc)" -E "Install" "$@")
fi
