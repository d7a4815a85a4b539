#!/bin/sh
# Runs its arguments with an X display (Debian's ParaView is X-only): the one in DISPLAY when
# there is one (Module/Scripts/test.sh runs the whole plugin suite under one Xvfb), else a
# private Xvfb through xvfb-run -a.
if [ -n "$DISPLAY" ]; then
  exec "$@"
fi
exec xvfb-run -a "$@"
