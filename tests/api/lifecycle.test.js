// Limits and shutdown: client limit (503), commands per second (429), malformed HTTP, and
// SIGTERM/SIGINT under load: every socket gets a close frame, the process exits 0.
import { test } from "node:test";
import assert from "node:assert/strict";
import WebSocket from "ws";
import { connect as tcpConnect } from "node:net";
import { startServer, api, connect, errorOf, sleep, withTimeout, TIMEOUT } from "./lib/server.js";

function upgradeStatus(server) {
  return new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws`);
    ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
    ws.on("open", () => {
      resolve("opened");
      ws.close();
    });
    ws.on("error", () => resolve("error"));
  });
}

test("the client limit refuses further connections with 503", async () => {
  const server = await startServer(["--max-clients", "3"]);
  try {
    const clients = await Promise.all([connect(server), connect(server), connect(server)]);
    assert.equal(await upgradeStatus(server), 503);
    const http = await api(server, "GET", "/api/v1/state").catch(() => ({ status: "closed" }));
    assert.equal(http.status, 503);
    await Promise.all(clients.map((c) => c.close()));
    await sleep(300);
    assert.equal(await upgradeStatus(server), "opened");
    assert.match(server.log(), /refused .*client limit 3/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("commands per second per client: 429 with Retry-After beyond the burst, reads unaffected", async () => {
  const server = await startServer(["--rate-limit", "2"]);
  try {
    const statuses = [];
    for (let i = 0; i < 12; i++) statuses.push((await api(server, "PATCH", "/api/v1/sim", { speed: 1 })).status);
    assert.ok(statuses.slice(0, 4).every((s) => s === 200), statuses.join());
    const limited = await api(server, "PATCH", "/api/v1/sim", { speed: 1 });
    assert.equal(limited.status, 429, statuses.join());
    assert.equal(errorOf(limited).code, "rate_limited");
    assert.equal(limited.headers.get("retry-after"), "1");
    assert.equal((await api(server, "GET", "/api/v1/state")).status, 200);
    // A socket has its own bucket.
    const c = await connect(server);
    const replies = [];
    for (let i = 0; i < 8; i++) replies.push((await c.request("PATCH", "/api/v1/sim", { speed: 1 })).status);
    assert.equal(replies[0], 200);
    assert.ok(replies.includes(429), replies.join());
    await c.close();
    await sleep(1100);
    assert.equal((await api(server, "PATCH", "/api/v1/sim", { speed: 1 })).status, 200, "the bucket refills");
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("malformed HTTP gets 400 and the server stays healthy", async () => {
  const server = await startServer();
  try {
    const answer = await withTimeout(
      new Promise((resolve) => {
        const s = tcpConnect(server.port, "127.0.0.1", () => s.write("\x01\x02 garbage\r\n\r\n"));
        let data = "";
        s.on("data", (d) => (data += d));
        s.on("close", () => resolve(data));
        s.on("error", () => resolve(data));
      }),
      TIMEOUT,
      "no answer to garbage",
    );
    assert.match(answer, /^HTTP\/1\.1 400/);
    assert.equal((await api(server, "GET", "/api/v1/healthz")).status, 200);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

for (const signal of ["SIGTERM", "SIGINT"]) {
  test(`${signal} under load: close frames to every socket, exit 0`, async () => {
    const server = await startServer(["--rate-limit", "0"]);
    const clients = await Promise.all(
      Array.from({ length: 20 }, (_, i) => connect(server, `?rate=${30 + i}&format=${i % 2 ? "json" : "binary"}`)));
    let stop = false;
    const load = (async () => {
      while (!stop) {
        await Promise.all([
          api(server, "GET", "/api/v1/state").catch(() => {}),
          api(server, "PATCH", "/api/v1/controller", { params: { k1: 5 } }).catch(() => {}),
        ]);
      }
    })();
    await sleep(1000);
    const code = await server.stop(signal);
    stop = true;
    await load;
    assert.equal(code, 0, server.log());
    const closes = await withTimeout(Promise.all(clients.map((c) => c.closedPromise)), TIMEOUT, "sockets not closed");
    assert.ok(closes.every((c) => c.code === 1001), JSON.stringify(closes.slice(0, 3)));
    assert.match(server.log(), /closing the sockets and stopping/);
    assert.match(server.log(), /stopped after \d+ steps/);
  });
}
