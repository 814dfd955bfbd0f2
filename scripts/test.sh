#!/usr/bin/env bash
# Builds psplab and runs every test via ctest: the GoogleTest suites, the API tests
# (tests/api: node --test against real `psplab serve` processes), the browser tests (tests/web:
# headless Debian chromium driven by playwright-core) and the runtime staging test
# (tests/docker), the style checks (style.*: line length, clang-format, ESLint from tools/lint).
# Their npm packages come from the committed package-lock.json files via npm ci. The suites of the
# threaded layers (live/, store/, net/, classroom/: ctest label `threaded`) also run under
# ThreadSanitizer (preset tsan) and ASan/UBSan (preset debug), each tree building only those suites
# (target threaded_tests), not the binary: they run none. Screenshots of the browser tests are kept
# in build/test-artifacts/web/. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh --with-browser
bash scripts/build.sh
# The JSON fuzz target (fuzz/: libFuzzer + ASan/UBSan, clang 14, fixed seed and input count):
# its preset builds only the engine and the JSON boundary sources.
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
ctest --preset fuzz
# ThreadSanitizer at -O1. Boost.Asio's fenced blocks are compiled out there
# (BOOST_ASIO_DISABLE_FENCED_BLOCK): ThreadSanitizer does not see fences anyway, and g++ refuses
# them under -fsanitize=thread with -Werror, which keeps psplab's own code free of them.
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$(nproc)"
ctest --preset tsan -j "$(nproc)"
cmake --preset debug >/dev/null
cmake --build --preset debug-threaded -j "$(nproc)"
ctest --preset debug-threaded -j "$(nproc)"
bash scripts/install-runtime.sh
bash scripts/npm-ci.sh tests/api tests/web tools/lint
ctest --preset release -j "$(nproc)"
