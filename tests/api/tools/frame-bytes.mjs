// Measures the WebSocket bytes per second of binary and JSON state frames (docs/protocol.md).
//   node tests/api/tools/frame-bytes.mjs [seconds=5] [ghosts=0]
// Starts its own `psplab serve` (build/release) on a free loopback port.
import { startServer, api, connect, sleep } from "../lib/server.js";

const seconds = Number(process.argv[2] ?? 5);
const ghosts = Number(process.argv[3] ?? 0);
const server = await startServer(["--rate-limit", "0"]);
for (let i = 0; i < ghosts; i++) await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } });
const cases = [];
for (const decimation of [1, 10])
  for (const format of ["binary", "json"]) cases.push({ format, decimation, client: await connect(server, `?rate=60&format=${format}&decimation=${decimation}`) });
await sleep(1000);
for (const c of cases) c.start = { bytes: c.client.bytes, frames: c.client.frames.length };
const t0 = Date.now();
await sleep(seconds * 1000);
const elapsed = (Date.now() - t0) / 1000;
console.log(`robots: ${1 + ghosts}, 60 Hz frames, ${elapsed.toFixed(1)} s`);
console.log("format  decimation  frames/s  bytes/s   bytes/frame");
for (const c of cases) {
  const bytes = c.client.bytes - c.start.bytes, frames = c.client.frames.length - c.start.frames;
  console.log(`${c.format.padEnd(7)} ${String(c.decimation).padStart(10)}  ${(frames / elapsed).toFixed(1).padStart(8)}  ${Math.round(bytes / elapsed).toString().padStart(8)}  ${Math.round(bytes / frames).toString().padStart(11)}`);
  c.client.ws.close();
}
await server.stop();
