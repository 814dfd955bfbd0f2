// A long session from outside: three ghosts, then controller changes (two gains each, as the panel
// sends them) at a steady rate; prints the loop's overruns and step-compute tail per block of
// changes, so that a loop that slows with the session's length shows as growing numbers.
//   [PSPLAB_BINARY=…/psplab] node tests/api/tools/long-session.mjs [changes=10000] [rate=125] [block=1000]
// Starts its own `psplab serve` (build/release unless PSPLAB_BINARY names another) on a free loopback port.
import { startServer, api, metric, sleep } from "../lib/server.js";

const changes = Number(process.argv[2] ?? 10000);
const rate = Number(process.argv[3] ?? 125);
const block = Number(process.argv[4] ?? 1000);
const server = await startServer(["--rate-limit", "0"]);
for (const kind of ["pid", "smc", "sofnn"]) await api(server, "POST", "/api/v1/ghosts", { controller: { kind } });

/** Counts of the step-compute histogram above 1 ms, and the overruns, from /metrics. */
async function loopFigures() {
  const text = (await api(server, "GET", "/api/v1/metrics")).text;
  const le1ms = metric(text, 'psplab_loop_step_compute_seconds_bucket{le="0.001"}');
  const all = metric(text, "psplab_loop_step_compute_seconds_count");
  return { overruns: metric(text, "psplab_loop_overruns_total"), slow: all - le1ms, steps: all };
}

console.log(`changes ${changes} at ${rate}/s with 3 ghosts; per block of ${block}:`);
console.log("changes   overruns  steps>1ms  real-time factor");
let before = await loopFigures();
let blockStart = performance.now();
const t0 = performance.now();
for (let k = 1; k <= changes; ++k) {
  const gain = 30 + (k % 20);
  const r = await api(server, "PATCH", "/api/v1/controller", { params: { k1: gain, k2: 3 + (k % 5) * 0.1 } });
  if (r.status !== 200) throw new Error(`change ${k}: ${r.status} ${r.text}`);
  const due = t0 + (k * 1000) / rate;
  const wait = due - performance.now();
  if (wait > 0) await sleep(wait);
  if (k % block === 0) {
    const now = await loopFigures();
    const wall = (performance.now() - blockStart) / 1000;
    console.log(`${String(k).padStart(7)}  ${String(now.overruns - before.overruns).padStart(9)}  ` +
                `${String(now.slow - before.slow).padStart(9)}  ${((now.steps - before.steps) / 1000 / wall).toFixed(3)}`);
    before = now;
    blockStart = performance.now();
  }
}
await server.stop();
