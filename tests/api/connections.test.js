// Connection limits (docs/protocol.md, "Limits"): at the global or the per-address limit the oldest
// idle connection is closed to admit a new one, so sockets that send nothing (or half a header)
// cannot lock /healthz and /metrics out; only busy connections (WebSockets) make the server answer
// 503; a request header that arrives too slowly is closed after --header-timeout.
import { test } from "node:test";
import assert from "node:assert/strict";
import { connect as tcpConnect } from "node:net";
import { startServer, api, connect, errorOf, metric, rawRequest, sleep, withTimeout } from "./lib/server.js";

/**
 * A raw TCP socket to `server` that sends `text` once connected and then nothing more. Resolves
 * once connected: { socket, data (what the server sent), closed (resolves with the ms from
 * connect to close) }.
 */
function openSocket(server, text = "", { localAddress } = {}) {
  return withTimeout(new Promise((resolve, reject) => {
    const socket = tcpConnect({ host: "127.0.0.1", port: server.port, localAddress });
    const s = { socket, data: "", closed: null, isClosed: false };
    socket.on("data", (d) => (s.data += d));
    socket.once("error", reject);
    socket.once("connect", () => {
      const opened = Date.now();
      s.closed = new Promise((done) => socket.once("close", () => {
        s.isClosed = true;
        done(Date.now() - opened);
      }));
      socket.on("error", () => {});
      if (text) socket.write(text);
      resolve(s);
    });
  }), 10_000, "connect");
}

/** One GET on a fresh connection (no keep-alive pool) from `localAddress`. */
function get(server, path, localAddress = "127.0.0.1") {
  return rawRequest(server, { path, localAddress, agent: false, headers: { Connection: "close" } });
}

const halfHeader = (server) => `GET /api/v1/state HTTP/1.1\r\nHost: 127.0.0.1:${server.port}`;

test("a server full of idle sockets closes the oldest idle one: /healthz and /metrics answer at once", async () => {
  const server = await startServer(["--max-clients", "20"]);
  const idle = [];
  try {
    for (let i = 0; i < 20; i++) idle.push(await openSocket(server, i % 2 ? halfHeader(server) : ""));
    await sleep(200);
    const started = Date.now();
    const health = await get(server, "/healthz");
    assert.equal(health.status, 200, health.text);
    assert.ok(Date.now() - started < 5000, `answered after ${Date.now() - started} ms`);
    await withTimeout(idle[0].closed, 5000, "the oldest idle socket is closed");
    assert.equal(idle[0].data, "", "an evicted socket gets no response");
    const metrics = await get(server, "/metrics");
    assert.equal(metrics.status, 200, metrics.text);
    assert.ok(metric(metrics.text, "psplab_connections_evicted_total") >= 1, metrics.text);
    assert.ok(idle.slice(2).every((s) => !s.isClosed), "younger idle sockets stay open");
    assert.match(server.log(), /closed an idle connection of 127\.0\.0\.1 \(idle \d+ s\) to admit 127\.0\.0\.1/);
    // The API keeps working for the next clients too.
    for (let i = 0; i < 5; i++) assert.equal((await api(server, "GET", "/api/v1/state")).status, 200);
  } finally {
    for (const s of idle) s.socket.destroy();
    assert.equal(await server.stop(), 0);
  }
});

test("busy connections are not evicted: with every slot a WebSocket the next client gets 503", async () => {
  const server = await startServer(["--max-clients", "3"]);
  try {
    const clients = await Promise.all([connect(server), connect(server), connect(server)]);
    const refused = await get(server, "/healthz");
    assert.equal(refused.status, 503);
    const e = errorOf(refused);
    assert.equal(e.code, "too_many_clients");
    assert.equal(e.field, "connections");
    assert.ok(clients.every((c) => c.closed === null), "no WebSocket was closed for it");
    await clients[0].close();
    await sleep(300);
    const metrics = await get(server, "/metrics");
    assert.equal(metrics.status, 200);
    assert.equal(metric(metrics.text, "psplab_clients_refused_total"), 1);
    assert.equal(metric(metrics.text, "psplab_connections_evicted_total"), 0);
    await Promise.all(clients.slice(1).map((c) => c.close()));
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("the per-address limit evicts that address's oldest idle socket, refuses it when all are busy", async () => {
  const server = await startServer(["--max-clients-per-address", "5"]);
  const idle = [];
  try {
    for (let i = 0; i < 5; i++) idle.push(await openSocket(server, i % 2 ? halfHeader(server) : ""));
    const other = await openSocket(server, "", { localAddress: "127.0.0.2" });  // older, another address
    await sleep(200);
    assert.equal((await get(server, "/healthz")).status, 200);
    await withTimeout(idle[0].closed, 5000, "the address's oldest idle socket is closed");
    await sleep(100);
    assert.ok(!other.isClosed, "another address's socket stays open");
    for (const s of idle) s.socket.destroy();
    await sleep(300);

    const clients = [];
    for (let i = 0; i < 5; i++) clients.push(await connect(server));
    const refused = await get(server, "/healthz");
    assert.equal(refused.status, 503);
    assert.equal(errorOf(refused).code, "too_many_clients");
    assert.equal(errorOf(refused).field, "connections_per_address");
    assert.equal((await get(server, "/healthz", "127.0.0.2")).status, 200, "another address is admitted");
    assert.ok(!other.isClosed);
    await Promise.all(clients.map((c) => c.close()));
    other.socket.destroy();
    await sleep(300);
    const metrics = await get(server, "/metrics");
    assert.equal(metric(metrics.text, "psplab_clients_refused_per_address_total"), 1);
    assert.match(server.log(), /refused 127\.0\.0\.1:\d+: per-address client limit 5/);
  } finally {
    for (const s of idle) s.socket.destroy();
    assert.equal(await server.stop(), 0);
  }
});

test("a request header that stalls or trickles is closed after --header-timeout; keep-alive waits longer", async () => {
  const server = await startServer(["--header-timeout", "1"]);
  try {
    const stalled = await openSocket(server, halfHeader(server));
    const silent = await openSocket(server);
    const trickle = await openSocket(server);
    const text = `${halfHeader(server)}\r\nX-Slow: ${"x".repeat(100)}`;
    let i = 0;
    const timer = setInterval(() => !trickle.isClosed && i < text.length && trickle.socket.write(text[i++]), 50);
    try {
      for (const [name, s] of [["stalled", stalled], ["silent", silent], ["trickle", trickle]]) {
        const ms = await withTimeout(s.closed, 6000, `the ${name} socket is closed`);
        assert.ok(ms >= 800, `${name} closed after ${ms} ms`);
        assert.equal(s.data, "", `${name}: closed without a response`);
      }
    } finally {
      clearInterval(timer);
    }

    // A kept-alive connection may wait longer than the header timeout between requests.
    const kept = await openSocket(server);
    const request = `GET /healthz HTTP/1.1\r\nHost: 127.0.0.1:${server.port}\r\n\r\n`;
    kept.socket.write(request);
    await sleep(300);
    kept.socket.write(request.slice(0, 10));  // the next request begins; its header completes later
    await sleep(500);
    kept.socket.write(request.slice(10));
    await sleep(1500);
    kept.socket.write(request);
    await sleep(500);
    assert.ok(!kept.isClosed, "the kept-alive connection is open");
    assert.equal(kept.data.match(/HTTP\/1\.1 200/g)?.length, 3, kept.data);
    kept.socket.destroy();

    const metrics = await get(server, "/metrics");
    assert.equal(metric(metrics.text, "psplab_http_header_timeouts_total"), 3, metrics.text);
    assert.match(server.log(), /closed 127\.0\.0\.1:\d+: request header not complete within 1 s/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
