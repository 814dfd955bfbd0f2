#!/usr/bin/env bash
# Builds psplab and runs every test via ctest: the GoogleTest suites, the API tests
# (tests/api: node --test against real `psplab serve` processes), the browser tests (tests/web:
# headless Debian chromium driven by playwright-core) and the runtime staging test
# (tests/docker). Their npm packages come from the committed package-lock.json files via npm ci.
# Screenshots of the browser tests are kept in build/test-artifacts/web/. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-browser
bash scripts/build.sh
# The JSON fuzz target (fuzz/: libFuzzer + ASan/UBSan, clang 14, fixed seed and input count):
# its preset builds only the engine and the JSON boundary sources.
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
ctest --preset fuzz
bash scripts/install-runtime.sh
bash scripts/npm-ci.sh tests/api tests/web
ctest --preset release -j "$(nproc)"
