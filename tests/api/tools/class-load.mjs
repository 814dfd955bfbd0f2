// A class from outside: N student sessions forked from the teacher's, a socket at 60 Hz on each and on
// the main one, for S seconds; prints per session the loop's overruns and steps (real-time factor),
// the frames each socket got against 60 per second, and the server's memory per session; the
// students' overruns per quarter of the run show whether they grow; the bytes each session's
// history holds and the CPU time of the one thread that records them all.
//   [PSPLAB_BINARY=…/psplab] node tests/api/tools/class-load.mjs [sessions=30] [seconds=60]
// Starts its own `psplab serve` (build/release unless PSPLAB_BINARY names another) on a free loopback port.
import { readdirSync, readFileSync } from "node:fs";
import { startServer, api, connect, metric, rss, sleep } from "../lib/server.js";

/** [s] of CPU time of the server's thread named `name` (utime + stime of /proc/PID/task/TID/stat). */
function threadCpu(pid, name) {
  for (const tid of readdirSync(`/proc/${pid}/task`))
    if (readFileSync(`/proc/${pid}/task/${tid}/comm`, "utf8").trim() === name) {
      const fields = readFileSync(`/proc/${pid}/task/${tid}/stat`, "utf8").split(") ")[1].split(" ");
      return (Number(fields[11]) + Number(fields[12])) / 100;  // clock ticks, 100 a second
    }
  return NaN;
}

const n = Number(process.argv[2] ?? 30);
const seconds = Number(process.argv[3] ?? 60);
const server = await startServer(["--rate-limit", "0", "--max-sessions", String(Math.max(n, 1))]);
const base = rss(server.proc.pid);
const ids = ["main"];
for (let k = 0; k < n; ++k) {
  const r = await api(server, "POST", "/api/v1/sessions", { name: `student ${k}` });
  if (r.status !== 201) throw new Error(`session ${k}: ${r.status} ${r.text}`);
  ids.push(r.json.id);
}
const perSession = (rss(server.proc.pid) - base) / Math.max(n, 1);
const prefix = (id) => (id === "main" ? "/api/v1" : `/api/v1/sessions/${id}`);
const figures = async () => Promise.all(ids.map(async (id) => {
  const text = (await api(server, "GET", `${prefix(id)}/metrics`)).text;
  return { overruns: metric(text, "psplab_loop_overruns_total"), steps: metric(text, "psplab_loop_steps_total") };
}));
const sockets = [];
for (const id of ids) sockets.push(await connect(server, id === "main" ? "?rate=60" : `?session=${id}&rate=60`));
await sleep(2000);  // settled
const before = await figures();
const recorderBefore = threadCpu(server.proc.pid, "psplab-history");
const framesBefore = sockets.map((c) => c.frames.length);
const t0 = performance.now();
const quarters = [];
let last = before;
for (let q = 1; q <= 4; ++q) {
  await sleep(t0 + (q * seconds * 1000) / 4 - performance.now());
  const now = await figures();
  quarters.push(now.slice(1).reduce((s, x, k) => s + x.overruns - last[k + 1].overruns, 0));
  last = now;
}
const wall = (performance.now() - t0) / 1000;
const after = last;
const frames = sockets.map((c, k) => (c.frames.length - framesBefore[k]) / (60 * wall));
const overruns = after.map((a, k) => a.overruns - before[k].overruns);
const rtf = after.map((a, k) => (a.steps - before[k].steps) / 1000 / wall);
const sum = (xs) => xs.reduce((a, b) => a + b, 0);
console.log(`${n} student sessions + the main one, a 60 Hz socket on each, ${wall.toFixed(1)} s:`);
console.log(`  memory per student session: ${(perSession / 2 ** 20).toFixed(1)} MiB (RSS ${
  (rss(server.proc.pid) / 2 ** 20).toFixed(0)} MiB in all)`);
console.log(`  overruns: main ${overruns[0]}, students total ${sum(overruns.slice(1))}, worst ${Math.max(...overruns)}`);
console.log(`  students' overruns per quarter: ${quarters.join(", ")}`);
console.log(`  real-time factor: min ${Math.min(...rtf).toFixed(3)}, mean ${(sum(rtf) / rtf.length).toFixed(3)}`);
console.log(`  frames delivered (of 60/s): min ${(100 * Math.min(...frames)).toFixed(1)} %, mean ${
  (100 * sum(frames) / frames.length).toFixed(1)} %`);
const recorder = threadCpu(server.proc.pid, "psplab-history") - recorderBefore;
const metricsText = (await api(server, "GET", "/api/v1/metrics")).text;
const bytes = ids.map((id) => metric(metricsText, `psplab_history_bytes{session="${id}"}`));
console.log(`  history: ${bytes[0]} bytes for the main session, ${Math.max(...bytes.slice(1))} for a student's ` +
  `(budget ${metric(metricsText, "psplab_history_budget_bytes")}); the recorder thread used ${
  (100 * recorder / wall).toFixed(2)} % of a CPU`);
for (const c of sockets) await c.close();
await server.stop();
