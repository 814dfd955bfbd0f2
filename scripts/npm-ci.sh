#!/usr/bin/env bash
# Installs the npm packages of each given folder from its committed package-lock.json with
# `npm ci`, skipping a folder whose node_modules was installed from the same lock file
# (a stamp beside it holds a copy), so a second run installs nothing.
#   bash scripts/npm-ci.sh web tests/api tests/web
set -euo pipefail
cd "$(dirname "$0")/.."
for dir in "$@"; do
  stamp="$dir/node_modules/.psplab-lock.json"
  if [ -f "$stamp" ] && cmp -s "$dir/package-lock.json" "$stamp"; then
    echo "npm-ci: $dir up to date"
    continue
  fi
  echo "npm-ci: installing $dir from its package-lock.json"
  (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$dir/package-lock.json" "$stamp"
done
