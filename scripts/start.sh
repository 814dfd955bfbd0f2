#!/usr/bin/env bash
# Builds psplab and starts the server: `psplab serve` with the dashboard on http://127.0.0.1:8080/
# (the circle with DGFNC from rest; REST /api/v1, WebSocket /ws, docs/protocol.md; Ctrl-C stops
# it). It prints the link to click, http://127.0.0.1:8080/?token=… (writes need that token), the
# class link for the students and the teacher's view. Extra arguments go to the CLI instead, e.g. `scripts/start.sh serve --port 9000` or
# `scripts/start.sh run assets/scenarios/push.json`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh --app-only
if (($#)); then
  exec build/release/server/psplab "$@"
fi
exec build/release/server/psplab serve
