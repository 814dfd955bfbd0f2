// A class from outside: N student sessions forked from the teacher's, a socket at 60 Hz on each and on
// the main one, each socket from an address of its own (127.1.x.y, as students behind no proxy), for
// S seconds. Prints the loops' real-time factor and overruns (per quarter: do they grow?), the
// frames each socket got against 60 a second, the latency from a sample's production to its
// receipt (p50/p99, every 6th frame decoded), the server's memory and CPU per session, and the CPU
// of the one thread that records every history.
//   [PSPLAB_BINARY=…/psplab] node tests/api/tools/class-load.mjs [sessions=30] [seconds=60] [serve options…]
// Starts its own `psplab serve` (build/release unless PSPLAB_BINARY names another) on a free loopback
// port with its default limits (--max-sessions only past 200, --rate-limit 0 for the set-up).
import { readdirSync, readFileSync } from "node:fs";
import WebSocket from "ws";
import { startServer, api, metric, rss, sleep } from "../lib/server.js";

/** [s] of CPU time of the server's threads whose name starts with `name` (utime + stime). */
function threadCpu(pid, name) {
  let sum = 0;
  for (const tid of readdirSync(`/proc/${pid}/task`))
    if (readFileSync(`/proc/${pid}/task/${tid}/comm`, "utf8").trim().startsWith(name)) {
      const fields = readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8").split(") ")[1].split(" ");
      sum += (Number(fields[11]) + Number(fields[12])) / 100;  // clock ticks, 100 a second
    }
  return sum;
}

/** [s] of CPU time of the whole server process. */
function processCpu(pid) {
  const fields = readFileSync(`/proc/${pid}/stat`, "utf8").split(") ")[1].split(" ");
  return (Number(fields[11]) + Number(fields[12])) / 100;
}

/** The source address of socket k: 127.1.0.1, 127.1.0.2, … (any 127/8 address is this machine's). */
const sourceAddress = (k) => `127.1.${(k + 1) >> 8}.${(k + 1) & 255}`;

/**
 * A lean subscriber: counts state frames, and for every 6th one reads the newest main-robot row's
 * wall_ns (the server's CLOCK_MONOTONIC, as Node's hrtime) for the latency.
 */
function subscribe(server, query, localAddress) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws${query}`, { localAddress });
  const socket = { frames: 0, latencies: [], counting: false, closed: false, error: null };
  let wallColumn = -1, rowSize = 0;
  ws.on("message", (data, isBinary) => {
    if (!isBinary) {
      const m = JSON.parse(data.toString());
      if (m.type === "hello") {
        rowSize = m.sample_fields.length;
        wallColumn = m.sample_fields.indexOf("wall_ns");
        socket.hello = true;
      }
      return;
    }
    if (!socket.counting) return;
    ++socket.frames;
    if (socket.frames % 6 !== 0 || wallColumn < 0) return;
    const view = new DataView(data.buffer, data.byteOffset, data.byteLength);
    let offset = 16, newest = NaN;
    for (let r = 0, count = view.getUint32(4, true); r < count; ++r) {
      const robot = view.getUint32(offset, true), n = view.getUint32(offset + 4, true);
      offset += 8;
      if (robot === 0 && n > 0) newest = view.getFloat64(offset + ((n - 1) * rowSize + wallColumn) * 8, true);
      offset += n * rowSize * 8;
    }
    if (Number.isFinite(newest)) socket.latencies.push(Number(process.hrtime.bigint() - BigInt(newest)) / 1e6);
  });
  ws.on("close", () => (socket.closed = true));
  ws.on("error", (e) => (socket.error = e.message));
  socket.ws = ws;
  return socket;
}

const quantile = (sorted, q) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
const sum = (xs) => xs.reduce((a, b) => a + b, 0);

const n = Number(process.argv[2] ?? 30);
const seconds = Number(process.argv[3] ?? 60);
const extra = process.argv.slice(4);
const server = await startServer(["--rate-limit", "0", ...(n > 200 ? ["--max-sessions", String(n)] : []), ...extra]);
try {
  const base = rss(server.proc.pid);
  const ids = ["main"];
  for (let k = 0; k < n; ++k) {
    const r = await api(server, "POST", "/api/v1/sessions", { name: `student ${k}` });
    if (r.status !== 201) throw new Error(`session ${k}: ${r.status} ${r.text}`);
    ids.push(r.json.id);
  }
  const perSession = (rss(server.proc.pid) - base) / Math.max(n, 1);
  const prefix = (id) => (id === "main" ? "/api/v1" : `/api/v1/sessions/${id}`);
  // each session's counters and when they were read [ms]
  const figures = async () => Promise.all(ids.map(async (id) => {
    const text = (await api(server, "GET", `${prefix(id)}/metrics`)).text;
    return { overruns: metric(text, "psplab_loop_overruns_total"), steps: metric(text, "psplab_loop_steps_total"),
             at: performance.now() };
  }));
  const sockets = ids.map((id, k) => subscribe(server, id === "main" ? "?rate=60" : `?session=${id}&rate=60`,
                                               sourceAddress(k)));
  for (let k = 0; k < 300 && !sockets.every((s) => s.hello || s.closed); ++k) await sleep(100);
  const refused = sockets.filter((s) => !s.hello);
  if (refused.length) throw new Error(`${refused.length} sockets got no hello (first: ${refused[0].error})`);
  await sleep(2000);  // settled
  const before = await figures();
  const recorderBefore = threadCpu(server.proc.pid, "psplab-history");
  const cpuBefore = processCpu(server.proc.pid);
  const ownBefore = process.cpuUsage();
  for (const s of sockets) s.counting = true;
  const t0 = performance.now();
  const quarters = [];
  let last = before;
  for (let q = 1; q <= 4; ++q) {
    await sleep(t0 + (q * seconds * 1000) / 4 - performance.now());
    const now = await figures();
    quarters.push(now.slice(1).reduce((s, x, k) => s + x.overruns - last[k + 1].overruns, 0));
    last = now;
  }
  for (const s of sockets) s.counting = false;
  const wall = (performance.now() - t0) / 1000;
  const cpu = processCpu(server.proc.pid) - cpuBefore;
  const own = process.cpuUsage(ownBefore);
  const after = last;
  const frames = sockets.map((s) => s.frames / (60 * wall));
  const overruns = after.map((a, k) => a.overruns - before[k].overruns);
  const rtf = after.map((a, k) => (a.steps - before[k].steps) / (a.at - before[k].at));  // steps/ms at 1 kHz
  const latencies = sockets.flatMap((s) => s.latencies).sort((a, b) => a - b);
  console.log(`${n} student sessions + the main one, a 60 Hz socket on each from its own address, ${wall.toFixed(1)} s:`);
  console.log(`  memory per student session: ${(perSession / 2 ** 20).toFixed(1)} MiB made, ${
    ((rss(server.proc.pid) - base) / Math.max(n, 1) / 2 ** 20).toFixed(1)} MiB now (RSS ${
    (rss(server.proc.pid) / 2 ** 20).toFixed(0)} MiB in all)`);
  console.log(`  server CPU: ${(100 * cpu / wall).toFixed(1)} % of a core, ${(100 * cpu / wall / ids.length).toFixed(2)
  } % per session`);
  console.log(`  this tool: ${(100 * (own.user + own.system) / 1e6 / wall).toFixed(1)} % of a core`);
  console.log(`  overruns: main ${overruns[0]}, students total ${sum(overruns.slice(1))}, worst ${Math.max(...overruns)}`);
  console.log(`  students' overruns per quarter: ${quarters.join(", ")}`);
  console.log(`  real-time factor: min ${Math.min(...rtf).toFixed(3)}, mean ${(sum(rtf) / rtf.length).toFixed(3)}`);
  console.log(`  frames delivered (of 60/s): min ${(100 * Math.min(...frames)).toFixed(1)} %, mean ${
    (100 * sum(frames) / frames.length).toFixed(1)} %, ${frames.filter((f) => f < 0.99).length} sockets below 99 %`);
  console.log(`  latency (sample produced → received, ${latencies.length} frames): p50 ${
    quantile(latencies, 0.5).toFixed(1)} ms, p99 ${quantile(latencies, 0.99).toFixed(1)} ms, max ${
    latencies.at(-1).toFixed(1)} ms`);
  const recorder = threadCpu(server.proc.pid, "psplab-history") - recorderBefore;
  const metricsText = (await api(server, "GET", "/api/v1/metrics")).text;
  const bytes = ids.map((id) => metric(metricsText, `psplab_history_bytes{session="${id}"}`));
  console.log(`  history: ${bytes[0]} bytes for the main session, ${Math.max(...bytes.slice(1))} for a student's ` +
    `(budget ${metric(metricsText, "psplab_history_budget_bytes")}); the recorder thread used ${
      (100 * recorder / wall).toFixed(2)} % of a CPU`);
  for (const s of sockets) s.ws.close();
} finally {
  await server.stop();
}
