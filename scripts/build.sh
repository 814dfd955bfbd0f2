#!/usr/bin/env bash
# Installs the prerequisites (idempotent), builds psplab with the `release` CMake preset and
# installs the dashboard's npm packages (web/, npm ci from its lock file; skipped when current).
# Used by start.sh, test.sh and the Dockerfile, so all three build the same way.
#   bash scripts/build.sh             everything: the binary, the test suites, the benchmarks
#   bash scripts/build.sh --app-only  only the psplab binary (what start.sh and the Docker image need)
set -euo pipefail
cd "$(dirname "$0")/.."
targets=()
case "${1:-}" in
  "") ;;
  --app-only) targets=(--target psplab) ;;
  *) echo "usage: scripts/build.sh [--app-only]" >&2; exit 2 ;;
esac
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" "${targets[@]}"
bash scripts/npm-ci.sh web
