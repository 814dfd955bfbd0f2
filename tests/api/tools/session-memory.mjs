// Memory per student session once its past is full: N student sessions forked from the teacher's
// run at the fastest speed until each holds the past's 600 s (and its 10 minutes of history), then
// at 1×; prints the server's resident memory per session, just made and full, and what each part
// says it holds (the history's rows, the past's bytes).
//   [PSPLAB_BINARY=…/psplab] node tests/api/tools/session-memory.mjs [sessions=6] [simulated_s=640]
// Starts its own `psplab serve` (build/release unless PSPLAB_BINARY names another) on a free loopback port.
import { startServer, api, metric, rss, sleep } from "../lib/server.js";

const n = Number(process.argv[2] ?? 6);
const simulated = Number(process.argv[3] ?? 640);
const server = await startServer(["--rate-limit", "0", "--max-sessions", String(Math.max(n, 1)), "--max-robots",
  String(4 * (n + 1))]);
const mib = (bytes) => (bytes / 2 ** 20).toFixed(2);
try {
  const base = rss(server.proc.pid);
  const ids = [];
  for (let k = 0; k < n; ++k) {
    const r = await api(server, "POST", "/api/v1/sessions", { name: `student ${k}` });
    if (r.status !== 201) throw new Error(`session ${k}: ${r.status} ${r.text}`);
    ids.push(r.json.id);
  }
  const made = rss(server.proc.pid);
  const sim = (id, body) => api(server, body ? "PATCH" : "GET", `/api/v1/sessions/${id}/sim`, body);
  for (const id of ids) await sim(id, { speed: "max" });
  for (;;) {
    const times = await Promise.all(ids.map(async (id) => (await sim(id)).json.time));
    if (Math.min(...times) >= simulated) break;
    await sleep(1000);
  }
  for (const id of ids) await sim(id, { speed: 1 });
  await sleep(2000);
  const full = rss(server.proc.pid);
  const past = (await sim(ids[0])).json.past_bytes;
  const history = metric((await api(server, "GET", "/metrics")).text, `psplab_history_bytes{session="${ids[0]}"}`);
  console.log(`${n} student sessions: ${mib((made - base) / n)} MiB each when made, ${mib((full - base) / n)} MiB ` +
    `after ${simulated} s of simulated time (history ${mib(history)} MiB, past ${mib(past)} MiB of it)`);
} finally {
  await server.stop();
}
