#!/usr/bin/env bash
# Builds psplab and starts it. Until the web server lands (its issue), "starting psplab" means
# the headless closed-loop run of the default scenario; extra arguments go to the CLI instead,
# e.g. `scripts/start.sh fk --d 0.25,0.27,0.22`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
if (($#)); then
  exec build/release/server/psplab "$@"
fi
exec build/release/server/psplab run assets/scenarios/circle-dgfnc.json --out out/circle-dgfnc
