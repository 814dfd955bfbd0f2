// A hostile page on another site, or a DNS-rebinding name, cannot read or drive a server on
// loopback; the server's own pages, scripts and curl keep working (docs/protocol.md, "Hosts and
// origins"). Every request here is sent raw, so Host and Origin are exactly what a browser would send.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { hostname } from "node:os";
import WebSocket from "ws";
import { startServer, api, errorOf, rawRequest, TIMEOUT, withTimeout } from "./lib/server.js";

let server;
before(async () => (server = await startServer(["--paused"])));
after(async () => assert.equal(await server.stop(), 0));

/** One raw request to `server` with exactly these headers; resolves { status, headers, json }. */
function raw(target, method, path, headers, body) {
  return rawRequest(target, { method, path, headers, setHost: false }, body);
}

const own = () => `127.0.0.1:${server.port}`;

/** Opens /ws with these headers; resolves "open" or the refusal's HTTP status. */
function upgrade(target, headers) {
  return withTimeout(new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${target.port}/ws`, { headers });
    ws.on("open", () => {
      ws.close();
      resolve("open");
    });
    ws.on("unexpected-response", (_req, res) => resolve(res.statusCode));
    ws.on("error", () => {});
  }), TIMEOUT, "upgrade");
}

test("a foreign Host (DNS rebinding) is refused for reads and writes, naming the field", async () => {
  for (const [method, path] of [["GET", "/api/v1/state"], ["GET", "/"], ["POST", "/api/v1/sim/reset"]]) {
    const r =
      await raw(server, method, path, { Host: `evil.example:${server.port}`, "Content-Type": "application/json" });
    assert.equal(r.status, 403, `${method} ${path}`);
    assert.equal(r.json.error.code, "forbidden_host");
    assert.equal(r.json.error.field, "host");
  }
  assert.equal(await upgrade(server, { Host: `evil.example:${server.port}` }), 403);
  for (const host of [own(), `localhost:${server.port}`, `[::1]:${server.port}`])
    assert.equal((await raw(server, "GET", "/api/v1/state", { Host: host })).status, 200, host);
});

test("another site's page can neither write nor open the socket; the server's own page can", async () => {
  const evil = { Host: own(), Origin: "http://evil.example", "Content-Type": "application/json" };
  for (const [method, path, body] of [
    ["POST", "/api/v1/sim/pause"], ["POST", "/api/v1/sim/reset"],
    ["PUT", "/api/v1/trajectory", JSON.stringify({ kind: "circle" })], ["DELETE", "/api/v1/disturbances"],
  ]) {
    const r = await raw(server, method, path, evil, body);
    assert.equal(r.status, 403, `${method} ${path}`);
    assert.equal(r.json.error.code, "forbidden_origin");
  }
  assert.equal((await raw(server, "GET", "/api/v1/state", evil)).status, 200, "reads stay open");
  assert.equal(await upgrade(server, { Origin: "http://evil.example" }), 403);
  assert.equal(await upgrade(server, { Origin: `http://${own()}` }), "open");
  const mine = { Host: own(), Origin: `http://${own()}`, "Content-Type": "application/json" };
  assert.equal((await raw(server, "POST", "/api/v1/sim/pause", mine)).status, 200);
  assert.equal((await raw(server, "POST", "/api/v1/sim/pause", { Host: own(), "Content-Type": "application/json" }))
    .status, 200, "curl and scripts send no Origin");
});

test("simple cross-site writes (no body, text/plain, a form) are refused with 415", async () => {
  for (const
         type of [undefined, "text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=b"]) {
    const headers = { Host: own(), ...(type ? { "Content-Type": type } : {}) };
    const r = await raw(server, "POST", "/api/v1/sim/reset", headers);
    assert.equal(r.status, 415, String(type));
    assert.equal(r.json.error.code, "unsupported_media_type");
    assert.equal(r.json.error.field, "content-type");
  }
  const before = await api(server, "GET", "/api/v1/state");
  assert.equal(before.json.paused, true, "none of them reached the session");
});

test("OPTIONS is answered: the methods, and a preflight refused for a foreign page", async () => {
  const plain = await raw(server, "OPTIONS", "/api/v1/sim/pause", { Host: own() });
  assert.equal(plain.status, 204);
  assert.equal(plain.headers.allow, "POST, OPTIONS");
  const preflight = await raw(server, "OPTIONS", "/api/v1/sim/pause",
    { Host: own(), Origin: "http://evil.example", "Access-Control-Request-Method": "POST" });
  assert.equal(preflight.status, 403);
  assert.equal(preflight.headers["access-control-allow-origin"], undefined);
  assert.equal((await raw(server, "OPTIONS", "/api/v1/nothing", { Host: own() })).status, 404);
});

test("--allow-origin lets one other page write, with CORS headers; --allow-host adds a name", async () => {
  const other = await startServer(["--allow-origin", "http://lab.example:8000", "--allow-host", "lab.example"]);
  try {
    const host = `127.0.0.1:${other.port}`;
    const preflight = await raw(other, "OPTIONS", "/api/v1/sim/pause",
      { Host: host, Origin: "http://lab.example:8000", "Access-Control-Request-Method": "POST" });
    assert.equal(preflight.status, 204);
    assert.equal(preflight.headers["access-control-allow-origin"], "http://lab.example:8000");
    const write = await raw(other, "POST", "/api/v1/sim/pause",
      { Host: host, Origin: "http://lab.example:8000", "Content-Type": "application/json" });
    assert.equal(write.status, 200);
    assert.equal(write.headers["access-control-allow-origin"], "http://lab.example:8000");
    assert.equal((await raw(other, "GET", "/api/v1/state", { Host: `lab.example:${other.port}` })).status, 200);
    assert.equal((await raw(other, "GET", "/api/v1/state", { Host: `evil.example:${other.port}` })).status, 403);
  } finally {
    assert.equal(await other.stop(), 0);
  }
});

test("listening on every address: the machine's own name is answered, a foreign one is not", async () => {
  const lan = await startServer([], { host: "0.0.0.0" });
  try {
    const name = hostname().toLowerCase();
    assert.equal((await raw(lan, "GET", "/api/v1/healthz", { Host: `${name}:${lan.port}` })).status, 200, name);
    assert.equal((await raw(lan, "GET", "/api/v1/healthz", { Host: `evil.example:${lan.port}` })).status, 403);
    assert.match(lan.log(), /answers to the host names .*127\.0\.0\.1/);
  } finally {
    assert.equal(await lan.stop(), 0);
  }
});

test("a refusal names no token and is logged", async () => {
  await raw(server, "POST", "/api/v1/sim/pause", { Host: own(), Origin: "http://evil.example" });
  assert.match(server.log(), /refused POST \/api\/v1\/sim\/pause from .*403/);
  assert.equal(errorOf(await api(server, "GET", "/api/v1/nothing")).code, "not_found");
});
