// The WebSocket stream: hello, state frames at the asked rate (binary and JSON), events after a
// REST change, socket commands, resume, and refusal of bad messages.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import WebSocket from "ws";
import { startServer, api, connect, frameSteps, sleep, withTimeout, TIMEOUT } from "./lib/server.js";

let server;
before(async () => {
  server = await startServer(["--rate-limit", "0"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** Collects frames for `ms` and checks that each robot's steps run on without gaps. */
async function framesFor(client, ms) {
  const start = client.frames.length;
  await sleep(ms);
  return client.frames.slice(start);
}

function assertContiguous(frames, decimation = 1) {
  let previous;
  for (const f of frames) {
    const steps = frameSteps(f);
    for (const s of steps) {
      assert.equal(s % decimation, 0);
      if (previous !== undefined) assert.equal(s, previous + decimation, `gap after step ${previous}`);
      previous = s;
    }
  }
}

test("hello: version, session, config, schema, robot, sample fields, subscription", async () => {
  const c = await connect(server);
  const h = c.hello;
  assert.equal(h.version, 2);
  assert.match(h.session, /^[0-9a-f]+$/);
  assert.equal(h.config.trajectory.kind, "circle");
  assert.ok(h.schema.controllers.dgfnc.length > 5);
  assert.ok(Array.isArray(h.robot.base_points) || typeof h.robot === "object");
  assert.equal(h.sample_fields[0], "step");
  assert.ok(h.sample_fields.includes("tool_error"));
  assert.deepEqual(h.subscription, { rate: 60, decimation: 1, format: "binary" });
  assert.equal(h.writes.token_required, false);
  await c.close();
});

test("binary state frames at the asked rate, every step once, in order", async () => {
  const c = await connect(server, "?rate=20");
  const frames = await framesFor(c, 2000);
  assert.ok(frames.length >= 8 && frames.length <= 2 * 20 + 4, `${frames.length} frames in 2 s at 20 Hz`);
  assert.ok(frames.every((f) => f.format === "binary"));
  assertContiguous(frames);
  const rows = frames.flatMap((f) => f.robots[0].rows);
  const stepIndex = c.hello.sample_fields.indexOf("step");
  const timeIndex = c.hello.sample_fields.indexOf("time");
  assert.ok(rows.every((r) => Math.abs(r[timeIndex] - r[stepIndex] * 1e-3) < 1e-9));
  await c.close();
});

test("JSON state frames with decimation", async () => {
  const c = await connect(server, "?rate=50&format=json&decimation=10");
  const frames = await framesFor(c, 1500);
  assert.ok(frames.length >= 5, `${frames.length} frames`);
  assert.ok(frames.every((f) => f.format === "json" && Number.isInteger(f.seq)));
  assertContiguous(frames, 10);
  await c.close();
});

test("both encodings carry the same numbers", async () => {
  const [b, j] =
    await Promise.all([connect(server, "?rate=30&format=binary"), connect(server, "?rate=30&format=json")]);
  await sleep(1000);
  const byStep = new Map();
  for (const f of b.frames)
    for (const row of f.robots[0].rows) byStep.set(row[0], Array.from(row));
  let compared = 0;
  for (const f of j.frames)
    for (const row of f.robots[0].rows)
      if (byStep.has(row[0])) {
        assert.deepEqual(row, byStep.get(row[0]));
        compared++;
      }
  assert.ok(compared > 50, `${compared} rows compared`);
  await Promise.all([b.close(), j.close()]);
});

test("subscribe message changes the rate; bad subscriptions are refused", async () => {
  const c = await connect(server, "?rate=100");
  const reply = c.next((m) => m.type === "subscribed");
  c.send({ type: "subscribe", id: 1, rate: 4 });
  assert.deepEqual((await reply).subscription, { rate: 4, decimation: 1, format: "binary" });
  await sleep(300);
  const frames = await framesFor(c, 2000);
  assert.ok(frames.length <= 4 * 2 + 3, `${frames.length} frames in 2 s at 4 Hz`);
  const bad = c.next((m) => m.type === "error");
  c.send({ type: "subscribe", id: 2, rate: 1000 });
  const e = await bad;
  assert.equal(e.status, 400);
  assert.equal(e.error.field, "rate");
  assert.equal(e.id, 2);
  await c.close();
  const refused = await new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws?rate=0`);
    ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
    ws.on("open", () => resolve("opened"));
  });
  assert.equal(refused, 400);
});

test("a REST change arrives as an event with the reply's sequence number", async () => {
  const c = await connect(server);
  const change = await api(server, "PATCH", "/api/v1/controller", { params: { k1: 7 } });
  assert.equal(change.status, 200);
  const event = await c.waitFor((m) => m.type === "event" && m.event.seq === change.json.event_seq, TIMEOUT, "event");
  assert.equal(event.event.kind, "change_applied");
  assert.equal(event.event.step, change.json.step);
  await c.close();
});

test("socket commands: same routes, replies by id, errors as replies", async () => {
  const c = await connect(server);
  const pause = await c.request("POST", "/api/v1/sim/pause");
  assert.equal(pause.status, 200);
  assert.ok(Number.isInteger(pause.body.step));
  const step = await c.request("POST", "/api/v1/sim/step", { steps: 3 });
  assert.equal(step.status, 200);
  assert.equal(step.body.step, pause.body.step + 3);
  const state = await c.request("GET", "/api/v1/state");
  assert.equal(state.body.paused, true);
  const missing = await c.request("GET", "/api/v1/nope");
  assert.equal(missing.status, 404);
  assert.equal(missing.body.error.code, "not_found");
  const bad = await c.request("PATCH", "/api/v1/sim", { speed: -1 });
  assert.equal(bad.status, 400);
  assert.equal(bad.body.error.field, "speed");
  const resume = await c.request("POST", "/api/v1/sim/resume");
  assert.equal(resume.status, 200);
  await c.close();
});

test("malformed and binary messages are refused; the socket stays usable", async () => {
  const c = await connect(server);
  for (const text of ["not json", "[1,2]", JSON.stringify({ type: "dance" }), JSON.stringify({ method: "GET" })]) {
    const e = c.next((m) => m.type === "error");
    c.send(text);
    assert.equal((await e).status, 400, text);
  }
  const binaryRefusal = c.next((m) => m.type === "error");
  c.ws.send(Buffer.from([1, 2, 3]));
  assert.equal((await binaryRefusal).status, 400);
  const pong = c.next((m) => m.type === "pong");
  c.send({ type: "ping", id: 9 });
  assert.equal((await pong).id, 9);
  await c.close();
});

test("an oversize message closes that socket with 1009; others are unaffected", async () => {
  const [big, other] = await Promise.all([connect(server), connect(server, "?rate=20")]);
  big.send(JSON.stringify({ type: "ping", pad: "x".repeat(200 * 1024) }));
  const closed = await withTimeout(big.closedPromise, TIMEOUT, "no close");
  assert.equal(closed.code, 1009);
  const before = other.frames.length;
  await sleep(500);
  assert.ok(other.frames.length > before);
  assert.equal((await api(server, "GET", "/api/v1/healthz")).status, 200);
  await other.close();
});

test("resume: ?since=SEQ replays the events missed while away, in order", async () => {
  const c = await connect(server);
  const last = c.hello.last_event_seq;
  await c.close();
  const a = await api(server, "PATCH", "/api/v1/controller", { params: { k2: 50 } });
  const b = await api(server, "PATCH", "/api/v1/controller", { params: { k2: 60 } });
  assert.equal(b.status, 200);
  const again = await connect(server, `?since=${last}`);
  assert.equal(again.hello.resume.since, last);
  assert.ok(again.hello.resume.replayed >= 2);
  await again.waitFor((m) => m.type === "event" && m.event.seq === b.json.event_seq, TIMEOUT, "replayed event");
  const seqs = again.events.map((e) => e.seq);
  assert.equal(seqs[0], last + 1);
  seqs.forEach((s, i) => i && assert.equal(s, seqs[i - 1] + 1));
  assert.ok(seqs.includes(a.json.event_seq));
  await again.close();
});

test("resume past the last event (another session's seq): reset, then live events, as GET /events says", async () => {
  const c = await connect(server, "?since=2147483647");
  assert.equal(c.hello.resume.reset, true);
  assert.equal(c.hello.resume.replayed, 0);
  const change = await api(server, "PATCH", "/api/v1/controller", { params: { k2: 55 } });
  assert.equal(change.status, 200);
  await c.waitFor((m) => m.type === "event" && m.event.seq === change.json.event_seq, TIMEOUT, "the live event");
  await c.close();
  const polled = await api(server, "GET", "/api/v1/events?since=2147483647");
  assert.equal(polled.json.reset, true);
  assert.equal(polled.json.next_seq, change.json.event_seq + 1);
  assert.equal((await api(server, "GET", `/api/v1/events?since=${change.json.event_seq}`)).json.reset, false);
});

test("ghost samples travel in the same frames, tagged by robot", async () => {
  const added = await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } });
  assert.equal(added.status, 200);
  const c = await connect(server, "?rate=20");
  const frame = await c.next((m) => m.type === "state" && m.robots.some((r) => r.robot === added.json.robot));
  const main = frameSteps(frame, 0), ghost = frameSteps(frame, added.json.robot);
  assert.deepEqual(ghost, main);  // lockstep: the same steps in the same frame
  await c.close();
  assert.equal((await api(server, "DELETE", `/api/v1/ghosts/${added.json.robot}`)).status, 200);
});

test("client joins and leaves are logged", async () => {
  await sleep(100);
  assert.match(server.log(), /ws client \d+ joined from 127\.0\.0\.1/);
  assert.match(server.log(), /ws client \d+ left/);
});

test("ping/pong keeps a quiet client; one that answers no pings is closed at the idle timeout", async () => {
  const quick = await startServer(["--ws-idle-timeout", "2"]);
  try {
    const silent = new WebSocket(`ws://127.0.0.1:${quick.port}/ws?rate=1`, { autoPong: false });
    const polite = new WebSocket(`ws://127.0.0.1:${quick.port}/ws?rate=1`);
    let pings = 0;
    polite.on("ping", () => pings++);
    const silentClosed = new Promise((resolve) => silent.on("close", () => resolve(Date.now())));
    const opened = Date.now();
    const when = await withTimeout(silentClosed, TIMEOUT, "the silent client was not closed");
    assert.ok(when - opened >= 1500, `closed after ${when - opened} ms`);
    await sleep(3000);
    assert.equal(polite.readyState, WebSocket.OPEN, "answering pings keeps the socket");
    assert.ok(pings >= 1);
    polite.close();
  } finally {
    assert.equal(await quick.stop(), 0);
  }
});
