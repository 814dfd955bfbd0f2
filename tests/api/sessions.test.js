// The class's sessions against a real server: 30 student sessions forked from the teacher's, one
// socket each, a push into one student's robot moves only that robot, a student's token writes its
// own session only; forks from the main session and from a student session carry the controller and
// its learned rules; removal, limits and bad bodies.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import WebSocket from "ws";
import { startServer, api, connect, errorOf, sleep, TIMEOUT } from "./lib/server.js";

const teacher = "teacher-token-1234";
let server;

before(async () => {
  server = await startServer(["--token", teacher, "--max-sessions", "32", "--rate-limit", "0"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

const create = (body, token = teacher) => api(server, "POST", "/api/v1/sessions", body, { token });
const sessions = async () => (await api(server, "GET", "/api/v1/sessions")).json.sessions;
/** The main robot's newest sample of a session, from GET …/state. */
const sample = async (prefix) => (await api(server, "GET", `${prefix}/state`)).json.robots[0].sample;

/** Removes every student session (the teacher's right). */
async function removeAll() {
  for (const s of await sessions())
    if (s.id !== "main") await api(server, "DELETE", `/api/v1/sessions/${s.id}`, undefined, { token: teacher });
}

test("30 students: own sessions, one socket each; a push moves only its robot; tokens write their own session only",
  async (t) => {
    t.after(removeAll);
    const made = [];
    for (let k = 0; k < 30; ++k) {
      const r = await create({ name: `student ${k}` });
      assert.equal(r.status, 201, r.text);
      assert.match(r.json.id, /^[0-9a-f]{8}$/);
      assert.equal(r.json.name, `student ${k}`);
      assert.match(r.json.token, /^[0-9a-f]{32}$/);
      assert.equal(r.json.url, `/?session=${r.json.id}&token=${r.json.token}`);
      made.push(r.json);
    }
    const listed = await sessions();
    assert.equal(listed.length, 31);
    assert.equal(listed[0].id, "main");
    for (const m of made) assert.ok(listed.some((s) => s.id === m.id && s.name === m.name), m.id);

    const sockets = [];
    for (const m of made) sockets.push(await connect(server, `?session=${m.id}&rate=10`));
    const mainSocket = await connect(server, "?rate=10");
    const ids = new Set(sockets.map((c) => c.hello.session));
    assert.equal(ids.size, 30, "every socket is on a session of its own");
    assert.ok(!ids.has(mainSocket.hello.session), "none on the main one");
    await mainSocket.close();
    await Promise.all(sockets.map((c) => c.waitFor((m) => m.type === "state", TIMEOUT, "a state frame")));
    assert.equal((await sessions()).filter((s) => s.clients === 1).length, 30, "one socket on each");

    // pause everyone, then push one: only that one's tool moves
    for (const m of made) {
      const r = await api(server, "POST", `/api/v1/sessions/${m.id}/sim/pause`, undefined, { token: m.token });
      assert.equal(r.status, 200, r.text);
    }
    assert.equal((await api(server, "POST", "/api/v1/sim/pause", undefined, { token: teacher })).status, 200);
    const pushed = made[7];
    const mainBefore = await sample("/api/v1");
    const push = { channel: "tool_force", profile: "step", force: [40, 0, 0], duration: 0.5 };
    const added = await api(server, "POST", `/api/v1/sessions/${pushed.id}/disturbances`, push,
      { token: pushed.token });
    assert.equal(added.status, 200, added.text);
    for (const m of made) {
      const r = await api(server, "POST", `/api/v1/sessions/${m.id}/sim/step`, { steps: 50 }, { token: m.token });
      assert.equal(r.status, 200, r.text);
    }
    const samples = await Promise.all(made.map((m) => sample(`/api/v1/sessions/${m.id}`)));
    const errors = samples.map((x) => x.tool_error).sort((a, b) => a - b);
    assert.notEqual(samples[7].disturbances, 0, "the pushed robot feels its push");
    assert.ok(samples[7].tool_error > errors[15], `the pushed robot's error ${samples[7].tool_error} m, the median ${
      errors[15]} m`);
    for (const [k, m] of made.entries()) {
      if (k === 7) continue;
      const others = await api(server, "GET", `/api/v1/sessions/${m.id}/disturbances`);
      assert.equal(others.json.disturbances.length, 0, `session ${k} holds no disturbance`);
      assert.equal(samples[k].disturbances, 0, `session ${k} feels none`);
    }
    assert.deepEqual(await sample("/api/v1"), mainBefore, "the main robot did not move (paused, not pushed)");
    const held = await api(server, "GET", `/api/v1/sessions/${pushed.id}/disturbances`);
    assert.equal(held.json.disturbances.length, 1);

    // rights: a student's token on another session, on the main one, and on the teacher's actions
    const other = await api(server, "POST", `/api/v1/sessions/${made[3].id}/sim/resume`, undefined,
      { token: made[4].token });
    assert.equal(other.status, 403);
    assert.equal(errorOf(other).field, "authorization");
    assert.match(errorOf(other).message, new RegExp(`student session '${made[4].id}'.*writes that session only`));
    assert.equal((await api(server, "POST", "/api/v1/sim/resume", undefined, { token: made[4].token })).status, 403);
    assert.equal((await create({ name: "sneaky" }, made[4].token)).status, 403);
    assert.equal((await api(server, "DELETE", `/api/v1/sessions/${made[3].id}`, undefined,
      { token: made[4].token })).status, 403);
    assert.equal((await api(server, "POST", `/api/v1/sessions/${made[3].id}/sim/resume`)).status, 401);
    assert.equal((await api(server, "POST", `/api/v1/sessions/${made[3].id}/sim/resume`, undefined,
      { token: teacher })).status, 200, "the teacher writes every session");

    // a socket command goes to the socket's own session, with the socket's token
    const own = await sockets[5].request("POST", "/api/v1/sim/resume", undefined, { token: made[5].token });
    assert.equal(own.status, 200);
    assert.equal((await api(server, "GET", `/api/v1/sessions/${made[5].id}/state`)).json.paused, false);
    assert.equal((await api(server, "GET", `/api/v1/sessions/${made[6].id}/state`)).json.paused, true);
    const foreign = await sockets[6].request("POST", "/api/v1/sim/resume", undefined, { token: made[5].token });
    assert.equal(foreign.status, 403);

    for (const c of sockets) await c.close();
    for (const m of made) assert.equal((await api(server, "DELETE", `/api/v1/sessions/${m.id}`, undefined,
      { token: teacher })).status, 200);
    assert.equal((await sessions()).length, 1);
  });

test("a fork carries the controller, its learned rules and the step; from a student's session too", async (t) => {
  t.after(removeAll);
  await api(server, "POST", "/api/v1/sim/resume", undefined, { token: teacher });
  await api(server, "PATCH", "/api/v1/controller", { params: { k1: 33 } }, { token: teacher });
  await sleep(1500);  // learns rules
  const mainRules = (await api(server, "GET", "/api/v1/controller/rules")).json;
  const mainStep = (await api(server, "GET", "/api/v1/state")).json.step;
  const a = await create({ name: "fork of main" });
  assert.equal(a.status, 201, a.text);
  const prefix = `/api/v1/sessions/${a.json.id}`;
  const forked = (await api(server, "GET", `${prefix}/controller`)).json;
  assert.equal(forked.params[0].k1, 33);
  const rules = (await api(server, "GET", `${prefix}/controller/rules`)).json;
  for (let j = 0; j < 3; ++j) assert.ok(rules[j].rules.length >= mainRules[j].rules.length, `joint ${j} rules`);
  assert.ok(rules[0].rules.length > 0, "rules were learned before the fork");
  assert.ok((await api(server, "GET", `${prefix}/state`)).json.step >= mainStep, "runs on from the main's step");

  await api(server, "PATCH", `${prefix}/controller`, { params: { k2: 300 } }, { token: a.json.token });
  const b = await create({ name: "fork of a fork", from: { session: a.json.id } });
  assert.equal(b.status, 201, b.text);
  const fromA = (await api(server, "GET", `/api/v1/sessions/${b.json.id}/controller`)).json.params[0];
  assert.deepEqual([fromA.k1, fromA.k2], [33, 300]);
  assert.equal((await api(server, "GET", "/api/v1/controller")).json.params[0].k2 !== 300, true,
    "the student's change stayed in the student's session");

  const fromScenario = await create({ name: "from a file", from: { scenario: {
    trajectory: { kind: "circle", radius: 0.02 }, controller: { kind: "pid" } } } });
  assert.equal(fromScenario.status, 201, fromScenario.text);
  const s = fromScenario.json.id;
  assert.equal((await api(server, "GET", `/api/v1/sessions/${s}/controller`)).json.kind, "pid");
  assert.equal((await api(server, "GET", `/api/v1/sessions/${s}/trajectory`)).json.radius, 0.02);
  for (const id of [a.json.id, b.json.id, s])
    assert.equal((await api(server, "DELETE", `/api/v1/sessions/${id}`, undefined, { token: teacher })).status, 200);
});

test("bad bodies, unknown sessions and the session limit are refused with the field and the limit", async (t) => {
  t.after(removeAll);
  const bad = async (body, field) => {
    const r = await create(body);
    assert.equal(r.status, 400, `${JSON.stringify(body)}: ${r.text}`);
    assert.equal(errorOf(r).field, field);
  };
  await bad({}, "name");
  await bad({ name: "" }, "name");
  await bad({ name: "x".repeat(61) }, "name");
  await bad({ name: "x", colour: "red" }, "colour");
  await bad({ name: "x", from: { session: "main", scenario: {} } }, "from");
  await bad({ name: "x", from: { scenario: { trajectory: { kind: "circle" }, controller: { kind: "nope" } } } },
    "from.scenario.controller.kind");
  const missing = await create({ name: "x", from: { session: "feedbeef" } });
  assert.equal(missing.status, 404);
  assert.equal(errorOf(missing).field, "from.session");
  assert.equal((await api(server, "GET", "/api/v1/sessions/feedbeef/state")).status, 404);
  assert.equal((await api(server, "DELETE", "/api/v1/sessions/main", undefined, { token: teacher })).status, 409);
  const status = await new Promise((resolve) => {
    const ws = new WebSocket(`ws://127.0.0.1:${server.port}/ws?session=feedbeef`);
    ws.on("unexpected-response", (_, res) => resolve(res.statusCode));
    ws.on("open", () => resolve("opened"));
  });
  assert.equal(status, 404, "no socket to an unknown session");

  const made = [];
  for (let k = 0; k < 32; ++k) made.push((await create({ name: `s${k}` })).json.id);
  const over = await create({ name: "one too many" });
  assert.equal(over.status, 409);
  assert.equal(errorOf(over).field, "sessions");
  assert.match(errorOf(over).message, /at most 32/);
  for (const id of made) await api(server, "DELETE", `/api/v1/sessions/${id}`, undefined, { token: teacher });
});
