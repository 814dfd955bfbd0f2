// Faults in a running server: a ghost's fault stops that ghost only (the main robot and another
// ghost keep stepping); a main-robot fault is in every later hello until a reset; --auto-reset
// resets a faulted session by itself, as an event, and it steps again.
import { test } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, connect, sleep, TIMEOUT } from "./lib/server.js";

async function ok(server, method, path, body) {
  const r = await api(server, method, path, body);
  assert.equal(r.status, 200, `${method} ${path}: ${r.text}`);
  return r.json;
}

/** Polls GET /events until one matches `pred`; returns it. */
async function eventWhere(server, pred, what) {
  const end = Date.now() + TIMEOUT;
  while (Date.now() < end) {
    const found = (await ok(server, "GET", "/api/v1/events?since=0&limit=10000")).events.find(pred);
    if (found) return found;
    await sleep(100);
  }
  throw new Error(`no ${what} event within ${TIMEOUT} ms`);
}

/** The newest step of each robot in GET /state. */
async function latestSteps(server) {
  const state = await ok(server, "GET", "/api/v1/state");
  return Object.fromEntries(state.robots.map((r) => [r.robot, r.sample?.step ?? -1]));
}

test("a ghost's fault stops that ghost only: the main robot and the other ghost keep stepping", async () => {
  const server = await startServer(["--rate-limit", "0", "--loop-timing", "modelled"]);
  try {
    // kp, kd at the defaults and ki = 10⁴: the integral winds up and the platform tilts over.
    const unstable = { controller: { kind: "pid", params: { ki: 10000 } } };
    const lost = (await ok(server, "POST", "/api/v1/ghosts", unstable)).robot;
    const steady = (await ok(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } })).robot;
    const fault = await eventWhere(server, (e) => e.kind === "fault", "fault");
    assert.equal(fault.data.robot, lost, `only the unstable ghost faults: ${fault.description}`);
    assert.match(fault.data.text, /tilt limit/);
    const before = await latestSteps(server);
    await sleep(1000);
    const after = await latestSteps(server);
    assert.ok(after[0] > before[0] + 50, `main robot: step ${before[0]} → ${after[0]}`);
    assert.ok(after[steady] > before[steady] + 50, `ghost ${steady}: step ${before[steady]} → ${after[steady]}`);
    assert.equal(after[lost], before[lost], `the faulted ghost ${lost} stays at its last good step`);
    const state = await ok(server, "GET", "/api/v1/state");
    assert.equal(state.faulted, false);
    assert.deepEqual(state.robots.map((r) => [r.robot, r.faulted]), [[0, false], [lost, true], [steady, false]]);
    const ghosts = (await ok(server, "GET", "/api/v1/ghosts")).ghosts;
    assert.match(ghosts.find((g) => g.robot === lost).fault, /tilt limit/);
    assert.equal(ghosts.find((g) => g.robot === steady).fault, null);
    const config = await ok(server, "GET", "/api/v1/config");
    const faulted = config.robots.find((r) => r.robot === lost).fault;
    assert.equal(faulted.text, fault.data.text);
    assert.equal(faulted.time, fault.time);
    assert.equal(config.robots.find((r) => r.robot === 0).fault, null);
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("a main-robot fault stops every robot and is in a later client's hello until a reset", async () => {
  const server = await startServer(["--rate-limit", "0", "--loop-timing", "modelled"]);
  try {
    await ok(server, "POST", "/api/v1/actions", { fault: [0, 1, 1] });  // motor 1 gives no torque: it tilts over
    const fault = await eventWhere(server, (e) => e.kind === "fault" && e.data.robot === 0, "main-robot fault");
    const state = await ok(server, "GET", "/api/v1/state");
    assert.equal(state.faulted, true);
    await sleep(300);
    assert.equal((await ok(server, "GET", "/api/v1/state")).step, state.step, "the loop stands");
    const late = await connect(server);
    const main = late.hello.config.robots.find((r) => r.robot === 0);
    assert.deepEqual(main.fault, { text: fault.data.text, step: fault.step, time: fault.time });
    assert.equal(late.hello.config.auto_reset, null);
    await late.close();
    await ok(server, "POST", "/api/v1/sim/reset");
    const again = await connect(server);
    assert.equal(again.hello.config.robots[0].fault, null, "gone after the reset");
    await again.close();
    await sleep(300);
    assert.ok((await ok(server, "GET", "/api/v1/state")).step > 0, "steps again");
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("--auto-reset 0.5 resets a faulted session by itself, as an event, and it steps again", async () => {
  const server = await startServer(["--rate-limit", "0", "--loop-timing", "modelled", "--auto-reset", "0.5"]);
  try {
    const c = await connect(server);
    assert.equal(c.hello.config.auto_reset, 0.5);
    await ok(server, "POST", "/api/v1/actions", { fault: [0, 1, 1] });
    const mainFault = (m) => m.type === "event" && m.event.kind === "fault" && m.event.data.robot === 0;
    const fault = await c.waitFor(mainFault, TIMEOUT, "fault");
    const faultAt = Date.now();
    const reset = await c.waitFor((m) => m.type === "event" && m.event.kind === "reset", TIMEOUT, "auto reset");
    const waited = Date.now() - faultAt;
    assert.ok(waited >= 400, `the reset came ${waited} ms after the fault, not before 0.5 s`);
    assert.equal(reset.event.data.auto, true);
    assert.equal(reset.event.data.fault, fault.event.data.text);
    assert.match(reset.event.description, /^auto reset after fault \(.*tilt limit.*\)$/);
    await sleep(500);
    const state = await ok(server, "GET", "/api/v1/state");
    assert.equal(state.faulted, false);
    assert.ok(state.step > 0 && state.time < fault.event.time, `stepping again from t = 0: step ${state.step}`);
    assert.match(server.log(), /event \d+ at step 0: auto reset after fault/);
    await c.close();
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
