#!/usr/bin/env bash
# Client-server check: starts pvserver on 127.0.0.1 at a free port, runs a test script from
# pvpython connected to it (--server HOST:PORT; the script loads the plugin on both sides), and
# stops the server.
#   client_server.sh test_plugin.py <IsoKD.so> <engine.vti> <out.png> -V <baseline> -T <dir>
set -euo pipefail
port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
pvserver --server-port="$port" --force-offscreen-rendering > "${TMPDIR:-/tmp}/isokd-pvserver-$port.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null || true' EXIT
for _ in $(seq 100); do
  if grep -q "Accepting connection" "${TMPDIR:-/tmp}/isokd-pvserver-$port.log" 2>/dev/null; then break; fi
  if ! kill -0 $server 2>/dev/null; then echo "pvserver exited:"; cat "${TMPDIR:-/tmp}/isokd-pvserver-$port.log"; exit 1; fi
  sleep 0.2
done
script=$1
shift
pvpython "$script" "$@" --server "127.0.0.1:$port"
