#!/usr/bin/env bash
# Installs every Debian 12 package psplab needs to build (and, with --with-browser, to run the
# browser tests). Idempotent: a second run installs nothing and skips `apt-get update` when all
# packages are already present.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git ca-certificates
  libeigen3-dev libboost1.81-dev nlohmann-json3-dev libsqlite3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-14 libclang-rt-14-dev clang-format-14   # the fuzz build; style.clang_format (scripts/format.sh)
  gnuplot-nox libmujoco-dev python3-yaml   # report figures, MuJoCo cross-check, Job manifest test
  sqlite3                                  # the API tests make half-made stores with its shell
  nginx openssl                            # tests/api/nginx_proxy.test.js: TLS in front of a real server
  nodejs
)
# npm runs the API tests' package install (tests/api, npm ci). Debian ships it as its own package;
# a Node.js that bundles npm (e.g. a vendor build of the nodejs package) needs none.
command -v npm >/dev/null 2>&1 || packages+=(npm)
# The browser tests (tests/web) drive Debian's chromium; only the test command needs it.
if [ "${1:-}" = "--with-browser" ]; then packages+=(chromium); fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  echo "install-deps: installing ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all packages present"
fi
