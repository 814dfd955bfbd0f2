// The class code against guessing, from outside: one client address sends wrong class codes to
// POST /api/v1/sessions as fast as the server answers, for S seconds, and prints the answers, how
// many codes were judged (psplab_class_code_wrong_total) against the attempts refused unjudged while
// the address backed off (psplab_class_code_backoff_total), the judged guesses per second, and how
// long half of the code's 32^10 values would take at that rate. The log lines the refusals left
// show that the log stays short.
//   [PSPLAB_BINARY=…/psplab] node tests/api/tools/guess-rate.mjs [seconds=30]
// Starts its own `psplab serve` (build/release unless PSPLAB_BINARY names another) on a free loopback port.
import http from "node:http";
import { startServer, api, metric } from "../lib/server.js";

const seconds = Number(process.argv[2] ?? 30);
const server = await startServer(["--rate-limit", "0"]);
const agent = new http.Agent({ keepAlive: true, maxSockets: 1 });
const post = (code) => new Promise((resolve, reject) => {
  const body = JSON.stringify({ name: "guess", class: code });
  const req = http.request({ host: "127.0.0.1", port: server.port, path: "/api/v1/sessions", method: "POST", agent,
    headers: { "content-type": "application/json", "content-length": Buffer.byteLength(body) } }, (res) => {
    res.resume();
    res.on("end", () => resolve(res.statusCode));
  });
  req.on("error", reject);
  req.end(body);
});
const counts = new Map();
const until = Date.now() + seconds * 1000;
for (let k = 0; Date.now() < until; ++k) {
  const status = await post(`WRONG${String(k).padStart(5, "0")}`.slice(0, 10));
  counts.set(status, (counts.get(status) ?? 0) + 1);
}
const metrics = (await api(server, "GET", "/api/v1/metrics")).text;
await server.stop();
const judged = metric(metrics, "psplab_class_code_wrong_total");
const unjudged = metric(metrics, "psplab_class_code_backoff_total");
const perSecond = judged / seconds;
const halfSpaceYears = 0.5 * 32 ** 10 / Math.max(perSecond, 1e-9) / (365.25 * 86400);
const logLines = server.log().split("\n").filter((l) => /class|refus/i.test(l)).length;
console.log(`${seconds} s from one address: ${[...counts].map(([s, n]) => `${n} × ${s}`).join(", ")}; ` +
            `${judged} codes judged (${perSecond.toFixed(3)}/s), ${unjudged} refused unjudged: half of 32^10 codes in ` +
            `${halfSpaceYears.toExponential(2)} years at that rate; ${logLines} log lines about them`);
