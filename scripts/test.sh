#!/usr/bin/env bash
# Builds psplab and runs every test (GoogleTest suites via ctest). Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
# The JSON fuzz target (fuzz/: libFuzzer + ASan/UBSan, clang 14, fixed seed and input count):
# its preset builds only the engine and the JSON boundary sources.
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
ctest --preset fuzz
ctest --preset release -j "$(nproc)"
