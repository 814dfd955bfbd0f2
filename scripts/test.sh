#!/usr/bin/env bash
# Builds psplab and runs every test via ctest: the GoogleTest suites and the API tests
# (tests/api: node --test against real `psplab serve` processes; their npm packages come from
# the committed package-lock.json via npm ci). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
(cd tests/api && npm ci --no-audit --no-fund --loglevel=error)
ctest --preset release -j "$(nproc)"
