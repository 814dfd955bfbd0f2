#!/usr/bin/env bash
# Installs the prerequisites (idempotent), builds psplab with the `release` CMake preset and
# installs the dashboard's npm packages (web/, npm ci from its lock file; skipped when current).
# Used by start.sh, test.sh and the Dockerfile, so all three build the same way.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
bash scripts/npm-ci.sh web
