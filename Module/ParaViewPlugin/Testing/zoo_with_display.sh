#!/bin/sh
# Runs its arguments with an X display (Debian's ParaView is X-only): the one in DISPLAY when
# there is one (Module/Scripts/test.sh runs the whole plugin suite under one Xvfb), else a
# private Xvfb through xvfb-run -a. The shared Xvfb now and then refuses a connection ("bad X
# server connection", seen twice in a row for one test in about 40 suite runs): the command then
# runs once more on a private Xvfb. Its output is shown as it comes (and kept to look for that).
if [ -z "$DISPLAY" ]; then
  exec xvfb-run -a "$@"
fi
log=$(mktemp)
status=$(mktemp)
trap 'rm -f "$log" "$status"' EXIT
{ "$@" 2>&1; echo $? > "$status"; } | tee "$log"
rc=$(cat "$status")
if [ "$rc" -ne 0 ] && grep -q "bad X server connection" "$log"; then
  echo "zoo_with_display.sh: the shared X display refused the connection; again on a private Xvfb"
  unset DISPLAY
  xvfb-run -a "$@"
  exit $?
fi
exit "$rc"
