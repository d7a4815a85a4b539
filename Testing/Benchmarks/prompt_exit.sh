#!/usr/bin/env bash
# How often zoo-render fails to exit promptly after an error with a render window alive (the
# issue: 4 of about 250 runs waited for ever on an llvmpipe thread in an exit handler).
#   bash Testing/Benchmarks/prompt_exit.sh [RUNS] [BUILD]      (250, build)
# Each run renders vtk_post_tet with a transfer function transparent everywhere, so that it fails
# after the frame ("the rendered image is blank") with its OSMesa window and llvmpipe's threads
# alive, by zoo, vtk-pt and vtk-bunyk in turn; a run still there after 30 s counts as a hang.
# Prints the counts of each outcome and the slowest run. A benchmark, not a test (it takes
# minutes).
set -u
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
runs=${1:-250}
build=${2:-$root/build}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
hangs=0 ok=0 other=0 slowest=0
mappers=(zoo vtk-pt vtk-bunyk)
for i in $(seq "$runs"); do
  mapper=${mappers[$((i % 3))]}
  start=$(date +%s%N)
  timeout 30 env DISPLAY= "$build/bin/zoo-render" --input "$root/Testing/Data/vtk_post_tet.vtu" \
    --tf "$root/Testing/Data/BadInput/tf_transparent.json" --size 128x128 --mapper "$mapper" \
    --output "$work/out.png" --exr "" --stats "" >/dev/null 2>"$work/err"
  rc=$?
  ms=$(( ($(date +%s%N) - start) / 1000000 ))
  [ "$ms" -gt "$slowest" ] && slowest=$ms
  if [ $rc -eq 124 ]; then
    hangs=$((hangs + 1))
  elif [ $rc -eq 1 ] && grep -q "the rendered image is blank" "$work/err"; then
    ok=$((ok + 1))
  else
    other=$((other + 1)); echo "run $i ($mapper): exit $rc: $(head -c 300 "$work/err")"
  fi
done
echo "prompt_exit: $runs runs on $(nproc) cpus, $(date +%F): $ok exited 1 with the error line," \
  "$hangs hung (30 s), $other other; slowest $slowest ms"
[ $hangs -eq 0 ] && [ $other -eq 0 ]
