# Browser tests of the dashboard: one ctest test per tests/web/*.test.js, each file with its own
# `psplab serve` and a headless Debian chromium (scripts/install-deps.sh --with-browser; npm
# packages by scripts/npm-ci.sh tests/api tests/web). One chromium at a time (RESOURCE_LOCK), so
# that the tests stay calm on a 2-core machine. Screenshots: build/test-artifacts/web/.
psplab_node_tests(web ${CMAKE_CURRENT_SOURCE_DIR} RESOURCE_LOCK chromium)
