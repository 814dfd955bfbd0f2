// /foxglove driven by Foxglove's own client library (@foxglove/ws-protocol's FoxgloveClient over the
// `ws` package): serverInfo and the recording's channels advertised, a subscription's
// FrameTransforms at about 60 Hz, the scene once a second, time messages with the simulated time, a
// ghost's channels coming and going, a client that stops reading holding back neither the loop nor
// another client; the controller's gains and the trajectory's settings as parameters, set through
// the same checks and rights as PATCH /controller (a value out of range, a student's token under the
// gains lock, no token: refused with a status message naming why, the parameter unchanged) and seen
// in GET /controller; the upgrade's refusals (no subprotocol of the protocol's, a token that is none).
//
//   PSPLAB_BINARY=build/release/server/psplab node --test tests/api/foxglove.test.js
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { randomBytes } from "node:crypto";
import WebSocket from "ws";
import foxglove from "@foxglove/ws-protocol";
import { startServer, api, joinClass, sleep, withTimeout, TIMEOUT } from "./lib/server.js";

const { FoxgloveClient } = foxglove;
const teacher = randomBytes(16).toString("hex");
let server, student;

before(async () => {
  server = await startServer(["--token", teacher, "--rate-limit", "0"]);
  student = await joinClass(server, "ann");
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/**
 * A FoxgloveClient on /foxglove`query`, with what it heard: serverInfo, channels by topic, status
 * messages, parameterValues answers by id, messages per subscription id, time messages.
 */
async function connect(query = "", protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) {
  const ws = new WebSocket(`ws://127.0.0.1:${server.port}/foxglove${query}`, protocols);
  const client = new FoxgloveClient({ ws });
  const heard = { channels: new Map(), status: [], answers: new Map(), messages: new Map(), times: [] };
  client.on("serverInfo", (info) => (heard.info = info));
  client.on("advertise", (channels) => channels.forEach((c) => heard.channels.set(c.topic, c)));
  client.on("unadvertise", (ids) => {
    for (const [topic, c] of heard.channels) if (ids.includes(c.id)) heard.channels.delete(topic);
  });
  client.on("status", (s) => heard.status.push(s));
  client.on("parameterValues", (p) => heard.answers.set(p.id, p.parameters));
  client.on("message", (m) => {
    const list = heard.messages.get(m.subscriptionId) ?? [];
    list.push({ at: performance.now(), time: m.timestamp, json: JSON.parse(new TextDecoder().decode(m.data)) });
    heard.messages.set(m.subscriptionId, list);
  });
  client.on("time", (t) => heard.times.push(t.timestamp));
  const closed = new Promise((resolve) => client.on("close", resolve));
  const failed = new Promise((_, reject) => client.on("error", reject));
  await withTimeout(Promise.race([until(() => heard.info && heard.channels.has("/tf")), failed]), TIMEOUT,
    "no serverInfo and advertise");
  return { client, ws, heard, close: () => (client.close(), closed) };
}

async function until(condition, ms = TIMEOUT) {
  for (const end = Date.now() + ms; Date.now() < end; await sleep(20)) if (condition()) return true;
  throw new Error(`not within ${ms} ms: ${condition}`);
}

/** getParameters/setParameters with an id; resolves the parameters answered. */
async function ask(c, op, what) {
  const id = randomBytes(4).toString("hex");
  if (op === "get") c.client.getParameters(what, id);
  else c.client.setParameters(what, id);
  await until(() => c.heard.answers.has(id));
  return Object.fromEntries(c.heard.answers.get(id).map((p) => [p.name, p.value]));
}

const gains = async (session = "") => {
  const path = session ? `/api/v1/sessions/${session}/controller` : "/api/v1/controller";
  const r = await api(server, "GET", path);
  assert.equal(r.status, 200, r.text);
  return r.json.params.map((joint) => joint.k1);
};

test("serverInfo and the recording's channels; FrameTransforms at about 60 Hz, scenes, time", async (t) => {
  const c = await connect(`?token=${teacher}`);
  assert.equal(c.ws.protocol, "foxglove.websocket.v1");
  assert.deepEqual([...c.heard.info.capabilities].sort(), ["parameters", "parametersSubscribe", "time"]);
  const schemas = { "/tf": "foxglove.FrameTransforms", "/joints": "psplab.JointStates",
                    "/scene": "foxglove.SceneUpdate", "/psplab/sample": "psplab.Sample",
                    "/psplab/events": "foxglove.Log" };
  for (const [topic, schemaName] of Object.entries(schemas)) {
    const ch = c.heard.channels.get(topic);
    assert.ok(ch, `${topic} advertised`);
    assert.equal(ch.schemaName, schemaName);
    assert.equal(ch.encoding, "json");
    assert.equal(JSON.parse(ch.schema).type, "object");
  }
  const tf = c.client.subscribe(c.heard.channels.get("/tf").id);
  const scene = c.client.subscribe(c.heard.channels.get("/scene").id);
  await until(() => c.heard.messages.get(tf)?.length > 0);
  const start = c.heard.messages.get(tf).length, t0 = performance.now();
  await sleep(3000);
  const seconds = (performance.now() - t0) / 1000;
  const rate = (c.heard.messages.get(tf).length - start) / seconds;
  // 60 Hz at most; a loaded 2-core machine may skip ticks, never burst
  t.diagnostic(`FrameTransforms at ${rate.toFixed(1)} Hz over ${seconds.toFixed(1)} s`);
  assert.ok(rate > 40 && rate < 64, `FrameTransforms at ${rate.toFixed(1)} Hz`);
  const last = c.heard.messages.get(tf).at(-1);
  const toPlatform = last.json.transforms.find((t) => t.child_frame_id === "platform");
  assert.equal(toPlatform.parent_frame_id, "base");
  assert.equal(BigInt(last.json.transforms[0].timestamp.sec) * 1_000_000_000n +
               BigInt(last.json.transforms[0].timestamp.nsec), last.time);  // the log time is the sample's
  const scenes = c.heard.messages.get(scene).length;
  assert.ok(scenes >= 3 && scenes <= 6, `${scenes} scenes in ${seconds.toFixed(1)} s (at once, then once a second)`);
  assert.ok(c.heard.messages.get(scene)[0].json.entities.length > 0);
  // time messages: the simulated time, going on
  assert.ok(c.heard.times.length > 100, `${c.heard.times.length} time messages`);
  assert.ok(c.heard.times.at(-1) > c.heard.times[0]);
  const sim = (await api(server, "GET", "/api/v1/sim")).json.time;
  assert.ok(Math.abs(Number(c.heard.times.at(-1)) / 1e9 - sim) < 1, `time ${c.heard.times.at(-1)} vs sim ${sim} s`);
  // unsubscribed: no more
  c.client.unsubscribe(tf);
  await sleep(200);
  const after = c.heard.messages.get(tf).length;
  await sleep(500);
  assert.equal(c.heard.messages.get(tf).length, after);
  await c.close();
});

test("a client that stops reading holds back neither the loop nor another client, and reads on", async (t) => {
  const slow = await connect(`?token=${teacher}`);
  const subs = new Map([...slow.heard.channels].map(([topic, ch]) => [topic, slow.client.subscribe(ch.id)]));
  const slowTf = subs.get("/tf");
  await until(() => slow.heard.messages.get(slowTf)?.length > 0);
  slow.ws._socket.pause();  // the kernel's buffers fill, then the server's queue for it
  const fast = await connect();
  const tf = fast.client.subscribe(fast.heard.channels.get("/tf").id);
  const step0 = (await api(server, "GET", "/api/v1/sim")).json.step, t0 = performance.now();
  await sleep(2500);
  const seconds = (performance.now() - t0) / 1000;
  const steps = (await api(server, "GET", "/api/v1/sim")).json.step - step0;
  const rate = fast.heard.messages.get(tf).length / seconds;
  assert.ok(rate > 40, `the other client's FrameTransforms at ${rate.toFixed(1)} Hz`);
  const period = (await api(server, "GET", "/api/v1/config")).json.simulation.control_period;
  assert.ok(steps * period > 0.8 * seconds, `${steps} steps in ${seconds.toFixed(1)} s: the loop kept its pace`);
  t.diagnostic(`${steps} steps in ${seconds.toFixed(1)} s, the other client at ${rate.toFixed(1)} Hz`);
  const before = slow.heard.messages.get(slowTf).length;
  slow.ws._socket.resume();
  await until(() => slow.heard.messages.get(slowTf).length > before + 10);
  await slow.close();
  await fast.close();
});

test("a ghost added is advertised with its own frames, and unadvertised when removed", async () => {
  const c = await connect(`?token=${teacher}`);
  const added = await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } }, { token: teacher });
  assert.equal(added.status, 200, added.text);
  const k = added.json.robot;
  await until(() => c.heard.channels.has(`/ghost/${k}/tf`));
  const sub = c.client.subscribe(c.heard.channels.get(`/ghost/${k}/tf`).id);
  await until(() => c.heard.messages.get(sub)?.length > 0);
  const frames = c.heard.messages.get(sub)[0].json.transforms.map((t) => t.child_frame_id);
  assert.ok(frames.includes(`ghost_${k}/platform`), frames.join(", "));
  assert.equal((await api(server, "DELETE", `/api/v1/ghosts/${k}`, undefined, { token: teacher })).status, 200);
  await until(() => !c.heard.channels.has(`/ghost/${k}/tf`));
  assert.ok(c.heard.channels.has("/tf"));
  await c.close();
});

test("the gains as parameters: read, set for all joints or one, seen in GET /controller", async () => {
  const c = await connect(`?token=${teacher}`);
  const all = await ask(c, "get", []);
  assert.equal(all["controller.kind"], "dgfnc");
  assert.ok("trajectory.kind" in all, Object.keys(all).join(", "));
  const [k1] = await gains();
  assert.deepEqual(await ask(c, "get", ["controller.k1"]), { "controller.k1": k1 });

  c.client.subscribeParameterUpdates(["controller.joint3.k1"]);
  const set = await ask(c, "set", [{ name: "controller.k1", value: 55, type: "float64" }]);
  assert.deepEqual(set, { "controller.k1": 55 });
  assert.deepEqual(await gains(), [55, 55, 55]);
  await until(() => [...c.heard.answers.values()].some((ps) => ps.some((p) => p.name === "controller.joint3.k1" &&
                                                                           p.value === 55)));
  assert.deepEqual(await ask(c, "set", [{ name: "controller.joint2.k1", value: 66 }]), { "controller.joint2.k1": 66 });
  assert.deepEqual(await gains(), [55, 66, 55]);
  // the trajectory's settings too, as PUT /trajectory
  const radius = all["trajectory.radius"] * 0.9;
  const setRadius = await ask(c, "set", [{ name: "trajectory.radius", value: radius }]);
  assert.deepEqual(setRadius, { "trajectory.radius": radius });
  assert.equal((await api(server, "GET", "/api/v1/trajectory")).json.radius, radius);
  assert.deepEqual(c.heard.status, []);
  await c.close();
});

test("a refused value: the parameter unchanged and a status message naming why", async () => {
  const c = await connect(`?token=${teacher}`);
  const before = await gains();
  assert.deepEqual(await ask(c, "set", [{ name: "controller.k1", value: -5 }]), { "controller.k1": before[0] });
  await until(() => c.heard.status.length > 0);
  assert.match(c.heard.status[0].message,
    /controller\.k1 refused: 400 invalid_field \(params\.k1\): must be .* got -5/);
  assert.equal(c.heard.status[0].level, 2);
  assert.deepEqual(await ask(c, "set", [{ name: "controller.nope", value: 1 }]), {});
  await until(() => c.heard.status.length > 1);
  assert.match(c.heard.status[1].message, /controller\.nope/);
  assert.deepEqual(await gains(), before);
  await c.close();

  // no token on a server with one: the read goes, the write is refused as PATCH /controller is
  const anon = await connect();
  assert.deepEqual(await ask(anon, "set", [{ name: "controller.k1", value: 77 }]), { "controller.k1": before[0] });
  await until(() => anon.heard.status.length > 0);
  assert.match(anon.heard.status[0].message, /refused: 401/);
  assert.deepEqual(await gains(), before);
  await anon.close();
});

test("a student's session: its own gains with its token, refused under the class's gains lock", async () => {
  const c = await connect(`?session=${student.id}&token=${student.token}`);
  assert.equal(c.heard.info.sessionId, student.id);
  assert.deepEqual(await ask(c, "set", [{ name: "controller.k1", value: 44 }]), { "controller.k1": 44 });
  assert.deepEqual(await gains(student.id), [44, 44, 44]);
  const lock = await api(server, "PATCH", "/api/v1/sessions", { gains_locked: true }, { token: teacher });
  assert.equal(lock.status, 200, lock.text);
  assert.deepEqual(await ask(c, "set", [{ name: "controller.k1", value: 45 }]), { "controller.k1": 44 });
  await until(() => c.heard.status.length > 0);
  assert.match(c.heard.status[0].message, /refused: 403 gains_locked/);
  assert.deepEqual(await gains(student.id), [44, 44, 44]);
  await api(server, "PATCH", "/api/v1/sessions", { gains_locked: false }, { token: teacher });
  await c.close();
});

test("the upgrade: refused without the subprotocol, for a token or a session that is none, from a page", async () => {
  const refused = (query, protocols, headers = {}) => new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${server.port}/foxglove${query}`, protocols, { headers });
    ws.on("unexpected-response", (req, res) => resolve(res.statusCode));
    ws.on("open", () => resolve("open"));
  });
  assert.equal(await refused("", ["other.v1"]), 400);
  assert.equal(await refused("", []), 400);
  assert.equal(await refused("?token=nope", ["foxglove.websocket.v1"]), 403);
  assert.equal(await refused("?session=nope", ["foxglove.websocket.v1"]), 404);
  // Foxglove's web app is another origin's page: allowed only with --allow-origin, as on /ws
  assert.equal(await refused("", ["foxglove.websocket.v1"], { origin: "https://app.foxglove.dev" }), 403);
  const sdk = await connect("", ["foxglove.sdk.v1"]);
  assert.equal(sdk.ws.protocol, "foxglove.sdk.v1");
  await sdk.close();
});
