// Heavy reads beside /healthz, against a real server: ten minutes of history (filled at full speed,
// then paused), eight clients reading it back to back, and /healthz answering within 150 ms at the
// 99th percentile all the while (the history runs on its own thread, never on the I/O thread). A
// reply larger than the cap is refused naming query.limit; past the heavy requests' capacity the
// next one is 503 busy with Retry-After.
import { test } from "node:test";
import assert from "node:assert/strict";
import { Worker } from "node:worker_threads";
import { startServer, api, errorOf, sleep } from "./lib/server.js";

const quantile = (values, q) => [...values].sort((a, b) => a - b)[Math.min(values.length - 1,
  Math.floor(q * values.length))];

test("eight clients reading ten minutes of history leave /healthz fast; too large a reply is refused", async () => {
  const server = await startServer(["--speed", "max", "--rate-limit", "0", "--loop-timing", "modelled"]);
  try {
    let time = 0;
    for (let k = 0; k < 1200 && time < 600; ++k) {
      await sleep(100);
      time = (await api(server, "GET", "/api/v1/state")).json.time;
    }
    assert.ok(time >= 600, `ten minutes simulated (${time} s)`);
    assert.equal((await api(server, "POST", "/api/v1/sim/pause", undefined, { token: server.token })).status, 200);

    const all = await api(server, "GET", "/api/v1/history?window=600&decimation=2&limit=65536");
    assert.equal(all.status, 400, all.text.slice(0, 200));
    assert.equal(errorOf(all).field, "query.limit");
    assert.match(errorOf(all).message, /more than 1048576 numbers per reply/);

    const heavy = "/api/v1/history?window=600&decimation=2&limit=65536&fields=tool_error,theta_1,theta_2,theta_3";
    const first = await api(server, "GET", heavy);
    assert.equal(first.status, 200, first.text.slice(0, 200));
    const samples = first.json.parts.reduce((n, p) => n + p.samples.length, 0);
    assert.ok(samples > 30000, `${samples} samples in ten minutes`);

    // the readers on a thread of their own, so that this one measures /healthz, not its own backlog
    const readers = new Worker(`
      const { parentPort, workerData } = require("node:worker_threads");
      const statuses = {};
      let reading = true;
      parentPort.on("message", () => (reading = false));
      Promise.all(Array.from({ length: 8 }, async () => {
        while (reading) {
          const r = await fetch(workerData.url);
          await r.arrayBuffer();
          const key = r.status === 503 ? (r.headers.get("retry-after") === "1" ? 503 : "503 without Retry-After")
            : r.status;
          statuses[key] = (statuses[key] ?? 0) + 1;
        }
      })).then(() => parentPort.postMessage(statuses));`, { eval: true, workerData: { url: server.origin + heavy } });
    const finished = new Promise((resolve) => readers.once("message", resolve));
    const latencies = [];
    const until = Date.now() + 8000;
    while (Date.now() < until) {
      const begin = performance.now();
      const r = await fetch(server.origin + "/api/v1/healthz");
      await r.arrayBuffer();
      latencies.push(performance.now() - begin);
      assert.equal(r.status, 200);
      await sleep(20);
    }
    readers.postMessage("stop");
    const statuses = new Map(Object.entries(await finished).map(([k, n]) => [Number(k) || k, n]));
    await readers.terminate();
    const p50 = quantile(latencies, 0.5), p99 = quantile(latencies, 0.99);
    console.log(`/healthz under 8 history readers: ${latencies.length} requests, p50 ${p50.toFixed(1)} ms, ` +
                `p99 ${p99.toFixed(1)} ms; history replies by status ${JSON.stringify([...statuses])}`);
    assert.ok(statuses.get(200) >= 8, `history was read (${JSON.stringify([...statuses])})`);
    assert.deepEqual([...statuses.keys()].filter((s) => s !== 200 && s !== 503), [], "only 200 or 503 busy");
    assert.ok(p99 <= 150, `/healthz p99 ${p99.toFixed(1)} ms (p50 ${p50.toFixed(1)} ms)`);
  } finally {
    await server.stop();
  }
});
