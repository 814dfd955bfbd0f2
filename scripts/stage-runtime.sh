#!/usr/bin/env bash
# Copies exactly the files psplab needs at run time into DIR (the Docker image's runtime stage,
# and the staging test tests/docker/runtime_stage.test.js):
#   DIR/bin/psplab            the release binary (scripts/build.sh)
#   DIR/web/                  the dashboard: index.html, style.css, src/, package files and
#                             node_modules (three, uplot: served as static files)
#   DIR/assets/               the shipped scenarios
# Run it as: psplab serve --web DIR/web (the binary does not look beside itself for web/).
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:?usage: stage-runtime.sh DIR}
binary=build/release/server/psplab
[ -x "$binary" ] || { echo "stage-runtime: $binary missing: run scripts/build.sh" >&2; exit 1; }
[ -d web/node_modules/three ] || { echo "stage-runtime: web/node_modules missing: run scripts/build.sh" >&2; exit 1; }
mkdir -p "$dir/bin" "$dir/web"
install -m 0755 "$binary" "$dir/bin/psplab"
cp -R web/index.html web/style.css web/src web/package.json web/package-lock.json web/node_modules "$dir/web/"
rm -f "$dir/web/node_modules/.psplab-lock.json"
cp -R assets "$dir/"
chmod -R a+rX "$dir"
echo "stage-runtime: staged into $dir ($(du -sh "$dir" | cut -f1))"
