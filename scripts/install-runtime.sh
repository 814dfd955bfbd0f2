#!/usr/bin/env bash
# Installs what the psplab runtime needs on Debian 12 beyond the base system: the shared libraries
# the binary links beyond libc/libstdc++ (MuJoCo, for `psplab mujoco-check`; SQLite, the store; tests/docker checks
# the list against `ldd`) and curl for the container's HEALTHCHECK. With `--user NAME` it also creates that unprivileged system user,
# and with `--data DIR` after it the store's folder (psplab serve --data) owned by that user
# (the Dockerfile's runtime stage). Idempotent; CI runs it too (tests/docker).
set -euo pipefail
user=""
data=""
if [ "${1:-}" = "--user" ]; then user=${2:?--user needs a name}; fi
if [ "${3:-}" = "--data" ]; then data=${4:?--data needs a folder}; fi

packages=(libmujoco2.2.2 libsqlite3-0 curl ca-certificates)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
if ((${#missing[@]})); then
  echo "install-runtime: installing ${missing[*]}"
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "install-runtime: all packages present"
fi
if [ -n "$user" ] && ! id "$user" >/dev/null 2>&1; then
  "${sudo_cmd[@]}" useradd --system --no-create-home --shell /usr/sbin/nologin "$user"
fi
if [ -n "$data" ]; then
  "${sudo_cmd[@]}" install -d -o "$user" -m 0750 "$data"
fi
