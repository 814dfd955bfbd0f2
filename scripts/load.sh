#!/usr/bin/env bash
# The load measurements of docs/load.md: starts `psplab serve` on 127.0.0.1:PORT, runs
# `psplab bench-ws` against it (100 WebSocket clients at 60 Hz, then GET /api/v1/state from 32
# keep-alive connections), stops the server with SIGTERM and prints both JSON reports.
# Needs a built tree (scripts/build.sh). Loopback only; every run is bounded in time.
#   bash scripts/load.sh [PORT] [SECONDS] [OUT_DIR]     # defaults: 18300, 30, build/load
set -euo pipefail
cd "$(dirname "$0")/.."
port=${1:-18300}
seconds=${2:-30}
out=${3:-build/load}
psplab=build/release/server/psplab
mkdir -p "$out"
# The WebSocket load runs off the CPU the server pins its simulation thread to (the last one;
# psplab serve --loop-cpu auto), as real clients would be on other machines; the GET /state load,
# which measures the I/O thread's throughput, may use every CPU.
pin_bench=""
cpus=$(nproc)
if [ "$cpus" -ge 2 ] && command -v taskset >/dev/null; then pin_bench="taskset -c 0-$((cpus - 2))"; fi
# mlockall needs an unlimited memlock limit (raising it needs root or CAP_SYS_RESOURCE)
ulimit -l unlimited 2>/dev/null || echo "load: memlock limit stays $(ulimit -l) KiB: memory will not be locked" >&2

"$psplab" serve --host 127.0.0.1 --port "$port" --data "$out/data" >"$out/serve.out" 2>"$out/serve.log" &
server=$!
trap 'kill -TERM "$server" 2>/dev/null || true' EXIT
for _ in $(seq 50); do
  grep -q http "$out/serve.out" 2>/dev/null && break
  sleep 0.1
done
if ! kill -0 "$server" 2>/dev/null || ! grep -q http "$out/serve.out"; then
  echo "load: the server did not start:" >&2
  cat "$out/serve.log" >&2
  exit 1
fi
echo "load: server pid $server on port $port; load average $(cut -d' ' -f1-3 /proc/loadavg)" >&2

$pin_bench "$psplab" bench-ws --mode ws --port "$port" --clients 100 --rate 60 --duration "$seconds" \
  --server-pid "$server" | tee "$out/ws.json"
"$psplab" bench-ws --mode state --port "$port" --clients 32 --duration "$((seconds < 10 ? seconds : 10))" \
  --server-pid "$server" | tee "$out/state.json"

kill -TERM "$server"
wait "$server" && echo "load: server exited 0 after SIGTERM" >&2
trap - EXIT
