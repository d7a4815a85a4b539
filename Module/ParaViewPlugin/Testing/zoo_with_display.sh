#!/bin/sh
# Runs its arguments with an X display (Debian's ParaView is X-only): the one in DISPLAY when
# there is one (Module/Scripts/test.sh runs the whole plugin suite under one Xvfb), else a
# private Xvfb through xvfb-run -a.
#
# Every Xvfb here runs with -noreset. Without it the server resets whenever its last client
# disconnects and refuses connections while it does: a client connecting then fails with VTK's
# "bad X server connection". ParaView opens and closes the display before it opens it for good,
# and the ranks of an MPI run and successive tests come and go, so that race hit about one test
# run in five. Testing/Benchmarks/xvfb_reset.py measures it (2026-12-22, 2 vCPUs: 30 to 93 of
# 600 connections refused without -noreset, none with it).
if [ -z "$DISPLAY" ]; then
  exec xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "$@"
fi
exec "$@"
