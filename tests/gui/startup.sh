#!/bin/sh
# gui.startup: `traverse FILE` must start and show the cloud. Run inside xvfb-run.
# usage: startup.sh TRAVERSE GRABBER FILE NAME
"$1" "$3" &
app=$!
"$2" "$4"
rc=$?
if ! kill "$app" 2>/dev/null; then
  echo "traverse exited before the screenshot"
  rc=1
fi
wait "$app" 2>/dev/null
exit $rc
