// Who may write: without --token a token is generated, printed with the start links and required
// from every client on every address (loopback included); --token (required); --open-writes (open,
// and the log says so); REST and socket alike.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, connect, errorOf } from "./lib/server.js";

const pause = (server, opts) => api(server, "POST", "/api/v1/sim/pause", undefined, opts);

test("by default a token is generated, printed in the links and required even on loopback", async () => {
  const server = await startServer([], { defaultAccess: true });
  try {
    assert.match(server.url, /^http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{32}$/);
    const teacher = new RegExp(`teacher's view: http://127\\.0\\.0\\.1:\\d+/teacher\\?token=${server.token}\n`);
    assert.match(server.stdout(), teacher);
    assert.equal((await pause(server)).status, 401);
    assert.equal((await pause(server, { token: server.token })).status, 200);
    assert.equal((await api(server, "GET", "/api/v1/state")).status, 200, "reads stay open");
    const c = await connect(server);
    assert.equal(c.hello.writes.token_required, true);
    assert.equal((await c.request("POST", "/api/v1/sim/resume")).status, 401);
    await c.close();
    assert.match(server.log(), /writes need the bearer token/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("--open-writes on loopback: anyone writes, no token printed, and the log says so", async () => {
  const server = await startServer(["--open-writes"]);
  try {
    assert.equal(server.token, null);
    assert.equal((await pause(server)).status, 200);
    const c = await connect(server);
    assert.equal(c.hello.writes.token_required, false);
    assert.equal((await c.request("POST", "/api/v1/sim/resume")).status, 200);
    await c.close();
    assert.match(server.log(), /writes open to every client \(--open-writes\)/);
    assert.match(server.log(), /warning: --open-writes/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("loopback with --token: writes need it (401 without, 403 wrong), reads stay open", async () => {
  const token = "loopback-secret-1";
  const server = await startServer(["--token", token]);
  try {
    assert.equal(server.token, token, "the link to click carries the given token");
    const none = await pause(server);
    assert.equal(none.status, 401);
    assert.equal(errorOf(none).code, "unauthorized");
    assert.match(none.headers.get("www-authenticate"), /Bearer/);
    const wrong = await pause(server, { token: "not-the-token" });
    assert.equal(wrong.status, 403);
    assert.equal(errorOf(wrong).code, "forbidden");
    assert.equal((await pause(server, { token })).status, 200);
    assert.equal((await api(server, "GET", "/api/v1/state")).status, 200);
    assert.equal((await api(server, "GET", "/api/v1/controller/snapshot")).status, 200);

    // Socket: commands without the token are refused; ?token=, an auth message or a token member let them through.
    const anon = await connect(server);
    assert.equal(anon.hello.writes.token_required, true);
    assert.equal(anon.hello.writes.authorized, false);
    assert.equal((await anon.request("POST", "/api/v1/sim/resume")).status, 401);
    assert.equal((await anon.request("GET", "/api/v1/state")).status, 200);
    assert.equal((await anon.request("POST", "/api/v1/sim/resume", undefined, { token: "nope" })).status, 403);
    const denied = anon.next((m) => m.type === "error");
    anon.send({ type: "auth", token: "nope" });
    assert.equal((await denied).status, 403);
    const auth = anon.next((m) => m.type === "auth");
    anon.send({ type: "auth", token });
    assert.equal((await auth).authorized, true);
    assert.equal((await anon.request("POST", "/api/v1/sim/resume")).status, 200);
    await anon.close();

    const withQuery = await connect(server, `?token=${token}`);
    assert.equal(withQuery.hello.writes.authorized, true);
    assert.equal((await withQuery.request("POST", "/api/v1/sim/pause")).status, 200);
    await withQuery.close();
    const withHeader = await connect(server, "", { headers: { authorization: `Bearer ${token}` } });
    assert.equal(withHeader.hello.writes.authorized, true);
    await withHeader.close();
    const member = await connect(server);
    assert.equal((await member.request("POST", "/api/v1/sim/resume", undefined, { token })).status, 200);
    assert.equal((await member.request("POST", "/api/v1/sim/pause")).status, 200, "a valid token sticks to the socket");
    await member.close();
    assert.match(server.log(), /refused POST \/api\/v1\/sim\/pause from 127\.0\.0\.1:\d+: 401/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test(
  "non-loopback listener without --token: a token is generated, printed and required even from loopback", async () => {
    const server = await startServer([], { host: "0.0.0.0", defaultAccess: true });
    try {
      assert.match(server.url, /^http:\/\/0\.0\.0\.0:\d+\/\?token=[0-9a-f]{32}$/);
      assert.equal((await pause(server)).status, 401);
      assert.equal((await pause(server, { token: "0".repeat(32) })).status, 403);
      assert.equal((await pause(server, { token: server.token })).status, 200);
      const c = await connect(server);
      assert.equal((await c.request("POST", "/api/v1/sim/resume")).status, 401);
      await c.close();
      const t = await connect(server, `?token=${server.token}`);
      assert.equal((await t.request("POST", "/api/v1/sim/resume")).status, 200);
      await t.close();
      assert.equal((await api(server, "GET", "/api/v1/state")).status, 200);
    } finally {
      assert.equal(await server.stop(), 0);
    }
  });

test("non-loopback listener with --open-writes: anyone writes, and the log warns", async () => {
  const server = await startServer(["--open-writes"], { host: "0.0.0.0" });
  try {
    assert.equal(server.token, null);
    assert.equal((await pause(server)).status, 200);
    assert.match(server.log(), /warning: --open-writes/);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("--token and --open-writes together are refused at start", async () => {
  await assert.rejects(startServer(["--token", "abcdefgh1", "--open-writes"]), /exited with 2/);
});

test("a wrong ?token= on the socket is refused at the upgrade", async () => {
  const server = await startServer(["--token", "loopback-secret-2"]);
  try {
    const { default: WebSocket } = await import("ws");
    const status = await new Promise((resolve) => {
      const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws?token=wrong`);
      ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
      ws.on("open", () => resolve("opened"));
    });
    assert.equal(status, 403);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
