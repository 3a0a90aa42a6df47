#!/usr/bin/env bash
# Runs a test script in the ParaView GUI and checks a screenshot of the whole window:
#   gui_screenshot.sh <paraview> <pvpython> <script> <out.png> <script arguments...>
# The script (paraview --script, no --exit) sets the session up and writes its checks to
# $ISOKD_TEST_READY; once the window has been painted, xwd dumps the screen and
# `pvpython <script> --check-screenshot <dump> <out.png> <checks>` decides; then ParaView is closed.
set -euo pipefail
paraview=$1 pvpython=$2 script=$3 out=$4
shift 4
ready="$out.checks.json"
# A fresh ParaView configuration (no user state), without the welcome dialog over the view.
config=$(mktemp -d)
trap 'rm -rf "$config"' EXIT
mkdir -p "$config/.config/ParaView"
echo '{ "GeneralSettings": { "ShowWelcomeDialog": 0 } }' > "$config/.config/ParaView/ParaView-UserSettings.json"
export HOME="$config" XDG_CONFIG_HOME="$config/.config"
rm -f "$ready" "$out.xwd" "$out"
ISOKD_TEST_ARGS="$*" ISOKD_TEST_READY="$ready" "$paraview" --script="$script" > "$out.log" 2>&1 &
pid=$!
for _ in $(seq 120); do
  [[ -f $ready ]] && break
  if ! kill -0 "$pid" 2> /dev/null; then
    echo "paraview ended before the script was done:" >&2
    tail -20 "$out.log" >&2
    exit 1
  fi
  sleep 1
done
[[ -f $ready ]] || { echo "the script did not finish within 120 s" >&2; kill "$pid"; exit 1; }
# The event loop paints the window and the view, slower on a loaded machine: the screen is
# dumped and checked every 2 s, up to 10 times, and the last check decides.
status=1
for _ in $(seq 10); do
  sleep 2
  xwd -root -silent -out "$out.xwd"
  if "$pvpython" "$script" --check-screenshot "$out.xwd" "$out" "$ready" > "$out.check.log" 2>&1; then
    status=0
    break
  fi
done
kill "$pid" 2> /dev/null || true
wait "$pid" 2> /dev/null || true
cat "$out.check.log"
exit $status
