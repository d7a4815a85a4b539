#!/usr/bin/env bash
# How a program treats its output files (see Module/Programs/zooProgramOutputs.h), for ctest:
#   OutputSafety.sh PROGRAM_NAME PROGRAM DATA_DIR WORK_DIR [HELPER]
# HELPER is zoo-render, which makes zoo-compare's input images. Each case is checked in turn:
#  1. a good run writes every output, non-empty, and leaves no temporary file;
#  2. a run that fails (a bad input, a blank image) leaves earlier outputs byte for byte;
#  3. a run whose writes all fail (a file-size limit of 0, as a full disk) exits 1 with one error
#     line naming the output and leaves earlier outputs byte for byte;
#  4. an output that is a symbolic link: the file it names is written, the link stays a link;
#  5. an output that is not a regular file (/dev/null, a folder) is refused, and left as it was.
set -u
name=$1 program=$2 data=$3 work=$4 helper=${5:-}
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
export DISPLAY=
failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }

# The outputs of each program, and the arguments of a good run and of a failing one.
case $name in
  zoo-render)
    outputs=(out.png out.exr out.json)
    good=(--input "$data/vtk_post_tet.vtu" --size 64x64 --output out.png --exr out.exr
      --stats out.json)
    bad=("${good[@]}" --tf "$data/BadInput/tf_transparent.json") ;; # fails after rendering
  zoo-reference)
    outputs=(out.exr out.json)
    good=(--input "$data/vtk_post_tet.vtu" --size 32x32 --exr out.exr --stats out.json)
    bad=("${good[@]}" --dolly 0.001) ;; # fails after rendering: the image is blank
  zoo-sortcheck)
    outputs=(out.json)
    good=(--input "$data/vtk_post_tet.vtu" --size 32x32 --json out.json)
    bad=("${good[@]}" --dolly 0.001) ;; # fails after the sort: nothing was checked
  zoo-compare)
    outputs=(out.json out.exr)
    "$helper" --input "$data/vtk_post_tet.vtu" --size 32x32 --output a.png --exr a.exr \
      >/dev/null 2>&1 || { echo "FAILED: zoo-render made no input image"; exit 1; }
    good=(a.exr a.png --json out.json --diff out.exr)
    bad=(a.exr missing.exr --json out.json --diff out.exr) ;;
  zoo-mesh)
    outputs=(out.json out.vtu) # the stats first: --output must end in .vtu
    good=(--shape torus --cells 2000 --output out.vtu --stats out.json)
    bad=(--surface "$data/BadInput/empty.vtk" --cells 2000 --output out.vtu --stats out.json) ;;
  *) echo "unknown program $name"; exit 1 ;;
esac

run() { # run ARGS...: sets rc, err
  "$program" "$@" >stdout.txt 2>stderr.txt
  rc=$?
  err=$(cat stderr.txt)
}
one_error_line() {
  local n
  n=$(grep -c "^$name: error: " stderr.txt)
  [ "$n" = 1 ] || fail "$1: expected one '$name: error:' line, got $n: $err"
  [ "$rc" = 1 ] || fail "$1: expected exit status 1, got $rc"
}
no_temporary_files() {
  local left
  left=$(find . -name '.*.tmp-*' | head -5)
  [ -z "$left" ] || fail "$1: temporary files left: $left"
}
set_earlier() { for f in "${outputs[@]}"; do echo "earlier output of $f" >"$f"; done; }
earlier_kept() {
  for f in "${outputs[@]}"; do
    [ "$(cat "$f" 2>/dev/null)" = "earlier output of $f" ] || fail "$1: $f was changed"
  done
}

# 1. a good run
run "${good[@]}"
[ "$rc" = 0 ] || fail "good run: exit status $rc: $err"
for f in "${outputs[@]}"; do [ -s "$f" ] || fail "good run: $f missing or empty"; done
no_temporary_files "good run"

# 2. a failing run
set_earlier
run "${bad[@]}"
one_error_line "failing run"
earlier_kept "failing run"
no_temporary_files "failing run"

# 3. every write fails (SIGXFSZ ignored, so write() returns EFBIG instead of killing)
set_earlier
# (stderr goes through a pipe: the limit would stop a file from catching it too)
err=$( (trap '' XFSZ; ulimit -f 0; exec "$program" "${good[@]}") 2>&1 >/dev/null)
rc=$?
printf '%s\n' "$err" >stderr.txt
one_error_line "writes failing"
echo "$err" | grep -Eq "(cannot write|writing) out\." || fail "writes failing: no output named: $err"
earlier_kept "writes failing"
no_temporary_files "writes failing"

# 4. an output that is a symbolic link (relative, into a sub-folder)
rm -f "${outputs[@]}"
mkdir -p real
first=${outputs[0]}
echo "old" >"real/$first"
ln -s "real/$first" "$first"
run "${good[@]}"
[ "$rc" = 0 ] || fail "symlink: exit status $rc: $err"
[ -L "$first" ] || fail "symlink: $first is no longer a link"
[ "$(stat -c %s "real/$first")" -gt 4 ] || fail "symlink: the target was not written"
no_temporary_files "symlink"
[ -z "$(find real -name '.*.tmp-*')" ] || fail "symlink: temporary files left beside the target"

# 5. outputs that are not regular files
for special in /dev/null folder; do
  mkdir -p folder
  args=()
  for a in "${good[@]}"; do [ "$a" = "$first" ] && args+=("$special") || args+=("$a"); done
  run "${args[@]}"
  one_error_line "output $special"
  echo "$err" | grep -q "not a regular file" || fail "output $special: not refused as such: $err"
done
[ -c /dev/null ] || fail "/dev/null is no longer a character device"
[ -d folder ] || fail "the folder was replaced"

if [ "$failures" != 0 ]; then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed"
