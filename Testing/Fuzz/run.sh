#!/usr/bin/env bash
# Runs the libFuzzer harnesses of a build made with ZOO_ENABLE_FUZZING (see README, "Tests"):
#   Testing/Fuzz/run.sh SECONDS [HARNESS ...]     (all three by default)
# ZOO_FUZZ_BUILD names the build folder (default: build-asan). Each harness keeps its corpus in
# <build>/Testing/Fuzz/corpus/<harness>, seeded on the first run from Testing/Data (and, for the
# image reader, 8x8 images rendered by the build's zoo-render and zoo-reference); what it finds
# lands in <build>/Testing/Fuzz/findings/<harness>-crash-* (turn each into a regression test).
# Prints "<harness>: N runs, no crash" or "<harness>: FAILED ..." and exits non-zero on a finding.
set -u
here=$(cd "$(dirname "$0")" && pwd)
source_dir=$(cd "$here/../.." && pwd)
build=${ZOO_FUZZ_BUILD:-$source_dir/build-asan}
seconds=${1:?usage: run.sh SECONDS [HARNESS ...]}
shift
harnesses=("$@")
[ ${#harnesses[@]} -gt 0 ] || harnesses=(FuzzTransferFunction FuzzImageReader FuzzMesh)
data=$source_dir/Testing/Data
work=$build/Testing/Fuzz
mkdir -p "$work/findings"
export DISPLAY=
# The sanitizers as the test job sets them (leaks inside Mesa suppressed, anything else a
# finding); libFuzzer reports a finding itself, so no abort.
source "$source_dir/Testing/Sanitizers/environment.sh"
export ASAN_OPTIONS=${ASAN_OPTIONS/:abort_on_error=1/}

seed() { # seed HARNESS CORPUS
  case $1 in
    FuzzTransferFunction)
      cp "$data"/*.json "$data"/BadInput/tf_*.json "$source_dir"/Testing/Programs/*.json "$2"/ ;;
    FuzzImageReader)
      (cd "$2" && "$build/bin/zoo-render" --input "$data/single_hex.vtu" --size 8x8 \
        --output seed.png --exr seed-render.exr --stats /tmp/zoo-fuzz-seed-$$.json >/dev/null 2>&1
       "$build/bin/zoo-reference" --input "$data/single_tet.vtu" --size 8x8 \
        --exr seed-reference.exr --stats /tmp/zoo-fuzz-seed-$$.json >/dev/null 2>&1
       rm -f /tmp/zoo-fuzz-seed-$$.json)
      [ -s "$2/seed.png" ] && [ -s "$2/seed-reference.exr" ] ||
        { echo "$1: FAILED to render the seed images"; return 1; } ;;
    FuzzMesh)
      for f in "$data"/*.vtk "$data"/*.vtu "$data"/BadInput/*.vtk "$data"/BadInput/*.vtu; do
        [ "$(stat -c %s "$f")" -le 200000 ] && cp "$f" "$2"/
      done ;;
  esac
}

status=0
for h in "${harnesses[@]}"; do
  bin=$build/bin/$h
  [ -x "$bin" ] || { echo "$h: FAILED: $bin not built (configure with -DZOO_ENABLE_FUZZING=ON)"; status=1; continue; }
  corpus=$work/corpus/$h
  if [ ! -d "$corpus" ]; then
    mkdir -p "$corpus"
    seed "$h" "$corpus" || { status=1; continue; }
    # What it found before, fixed since, seeds it too.
    [ -d "$here/Regressions/$h" ] && cp "$here/Regressions/$h"/* "$corpus"/
  fi
  log=$work/$h.log
  common=(-max_total_time="$seconds" -timeout=30 -rss_limit_mb=4096 -max_len=262144
    -print_final_stats=1 -artifact_prefix="$work/findings/$h-")
  if [ "$h" != FuzzMesh ]; then
    "$bin" "${common[@]}" "$corpus" >"$log" 2>&1
    rc=$?
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    if [ $rc -eq 0 ]; then
      echo "$h: ${runs:-0} runs, no crash ($seconds s, corpus $(ls "$corpus" | wc -l) inputs)"
    else
      echo "$h: FAILED (exit $rc after ${runs:-?} runs): see $log and $work/findings"
      grep -E "ERROR: |SUMMARY: |runtime error" "$log" | head -5
      status=1
    fi
    continue
  fi
  # The mesh harness goes through VTK's readers first, and they crash, leak or run out of memory
  # on some malformed files (RELIABILITY.md). So it runs in fork mode, going on past every finding,
  # and each finding is replayed afterwards, the harness saying which stage it was in: one inside
  # VTK's reader is counted as VTK's, one anywhere after it fails the run.
  before=$(mktemp)
  ls "$work/findings" >"$before"
  "$bin" "${common[@]}" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    "$corpus" >"$log" 2>&1
  rc=$?
  runs=$(grep -oE '^#[0-9]+: cov:' "$log" | grep -oE '[0-9]+' | tail -1)
  ours=0 vtk=0
  for f in $(ls "$work/findings" | grep "^$h-" | grep -vxFf "$before"); do
    stage=$(ZOO_FUZZ_REPORT_STAGE=1 timeout 300 "$bin" -rss_limit_mb=4096 -timeout=30 \
      "$work/findings/$f" 2>&1 | grep -o 'FuzzMesh stage: .*' | tail -1)
    if [ "$stage" = "FuzzMesh stage: VTK reader" ]; then
      vtk=$((vtk + 1))
      mv "$work/findings/$f" "$work/findings/vtk-reader-$f"
    else
      ours=$((ours + 1))
      echo "$h: finding $f after the reader (${stage:-no stage reached})"
    fi
  done
  rm -f "$before"
  if [ $rc -eq 0 ] && [ $ours -eq 0 ]; then
    echo "$h: ${runs:-0} runs, no crash in ZooVolume ($seconds s, corpus $(ls "$corpus" | wc -l)" \
      "inputs; $vtk faults inside VTK's readers, kept in $work/findings/vtk-reader-*)"
  else
    echo "$h: FAILED (exit $rc after ${runs:-?} runs, $ours findings after the reader):" \
      "see $log and $work/findings"
    status=1
  fi
done
exit $status
