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
        if [ "$(stat -c %s "$f")" -le 200000 ]; then cp "$f" "$2"/ || return 1; fi
      done ;;
  esac
  return 0
}

status=0
for h in "${harnesses[@]}"; do
  bin=$build/bin/$h
  [ -x "$bin" ] || { echo "$h: FAILED: $bin not built (configure with -DZOO_ENABLE_FUZZING=ON)"; status=1; continue; }
  corpus=$work/corpus/$h
  if [ ! -d "$corpus" ]; then
    # Seeded into a folder of its own, renamed only once complete: a seed that fails is tried
    # again by the next run instead of leaving an empty corpus behind.
    rm -rf "$corpus.seeding" && mkdir -p "$corpus.seeding"
    seed "$h" "$corpus.seeding" || { echo "$h: FAILED to seed $corpus"; status=1; continue; }
    mv "$corpus.seeding" "$corpus"
  fi
  # What it found before, dealt with since, seeds every run.
  if [ -d "$here/Regressions/$h" ]; then
    cp "$here/Regressions/$h"/* "$corpus"/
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
  # on some malformed files (RELIABILITY.md), some only after what earlier inputs left on the heap.
  # So it runs in fork mode, going on past every fault, each process keeping the stage it is in
  # (FuzzMesh.cxx: ZOO_FUZZ_STAGE_DIR): a process that died inside VTK's reader is VTK's fault, one
  # that died anywhere after it fails the run, and so does any finding of an earlier run that was
  # not laid at VTK's door (until it is dealt with and moved to Regressions/).
  stale=$(ls "$work/findings" | grep "^$h-")
  stages=$(mktemp -d)
  # Each process's sanitizer report goes to a file of its own too (asan.PID beside stage-PID):
  # fork mode shows only the first line of each.
  ZOO_FUZZ_STAGE_DIR=$stages ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$stages/asan" \
    UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$stages/asan" \
    "$bin" "${common[@]}" -fork=1 -ignore_crashes=1 -ignore_ooms=1 -ignore_timeouts=1 \
    "$corpus" >"$log" 2>&1
  # In fork mode libFuzzer exits with its last job's status, which may be a fault it was told to
  # go on past: what decides is that it ran to its end and where the processes died.
  finished=0
  grep -q "^INFO: exiting:" "$log" && finished=1
  runs=$(grep -oE '^#[0-9]+: cov:' "$log" | grep -oE '[0-9]+' | tail -1)
  vtk=0 ours=0
  for f in "$stages"/stage-*; do
    [ -e "$f" ] || continue
    if [ "$(tr -d ' ' <"$f")" = "VTKreader" ]; then
      vtk=$((vtk + 1))
    else
      ours=$((ours + 1))
      pid=${f##*stage-}
      report=$work/findings/$h-died-in-zoovolume-$pid.txt
      cat "$stages/asan.$pid" >"$report" 2>/dev/null
      echo "$h: process $pid died in stage '$(tr -s ' ' <"$f")':" \
        "$(grep -m1 -E 'ERROR|runtime error' "$report" || echo 'no sanitizer report (killed?)')"
    fi
  done
  rm -rf "$stages"
  for f in $(ls "$work/findings" | grep "^$h-"); do
    if [ $ours -eq 0 ] && ! grep -qxF "$f" <<<"$stale"; then
      mv "$work/findings/$f" "$work/findings/vtk-reader-$f"
    fi
  done
  stale_count=$(grep -c . <<<"$stale")
  if [ $finished -eq 1 ] && [ $ours -eq 0 ] && [ "$stale_count" -eq 0 ]; then
    echo "$h: ${runs:-0} runs, no crash in ZooVolume ($seconds s, corpus $(ls "$corpus" | wc -l)" \
      "inputs; $vtk processes died inside VTK's readers, their inputs in" \
      "$work/findings/vtk-reader-*)"
  else
    echo "$h: FAILED (ran to its end: $finished; ${runs:-?} runs; $ours processes died after" \
      "the reader; $stale_count findings of earlier runs): see $log and $work/findings"
    status=1
  fi
done
exit $status
