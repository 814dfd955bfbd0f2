#!/usr/bin/env bash
# Builds psplab and serves the dashboard: the live simulation (the circle under DGFNC, from rest)
# behind http://localhost:8080 (REST /api/v1, WebSocket /ws; docs/protocol.md). Ctrl-C stops it.
# Extra arguments go to the CLI instead, e.g. `scripts/start.sh fk --d 0.25,0.27,0.22` or
# `scripts/start.sh serve --port 9000 --scenario assets/scenarios/push.json`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if (($#)); then
  exec build/release/server/psplab "$@"
fi
echo "start: open http://localhost:8080 in a browser"
exec build/release/server/psplab serve --host 127.0.0.1 --port 8080
