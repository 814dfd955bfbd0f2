#!/usr/bin/env bash
# Builds psplab and runs every test (GoogleTest suites via ctest). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --preset release -j "$(nproc)"
