// POST /api/v1/session/scenario and the demos: a shipped demo fetched from GET /demos/{name} and
// posted resets the live session into it (trajectory, controller, ghosts, its timeline from
// t = 0); bad scenarios are refused naming the field, with the session unchanged; the write
// route's token, rate limit and body limit hold.
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync, readdirSync } from "node:fs";
import { join } from "node:path";
import { startServer, api, connect, errorOf, repo, sleep, TIMEOUT } from "./lib/server.js";

const scenarios = join(repo, "assets/scenarios");
const file = (name) => JSON.parse(readFileSync(join(scenarios, `${name}.json`), "utf8"));

async function ok(server, method, path, body, opts) {
  const r = await api(server, method, path, body, opts);
  assert.equal(r.status, 200, `${method} ${path}: ${r.text}`);
  return r.json;
}

test("GET /demos lists the shipped scenarios with a title; GET /demos/{name} serves each file", async () => {
  const server = await startServer();
  try {
    const { demos } = await ok(server, "GET", "/api/v1/demos");
    const names = readdirSync(scenarios).filter((f) => f.endsWith(".json")).map((f) => f.slice(0, -5));
    const titled = names.filter((name) => "title" in file(name));
    assert.deepEqual(demos.map((d) => d.name), titled.sort());
    for (const name of ["paper-circle", "push", "payload-step", "circle-warmstart", "paper-warmstart", "dgfnc-vs-pid"])
      assert.ok(demos.some((d) => d.name === name), `${name} is a demo`);
    for (const d of demos) {
      const scenario = file(d.name);
      assert.equal(d.title, scenario.title);
      assert.equal(d.description, scenario.description);
      assert.ok(d.summary.length > 0 && scenario.description.startsWith(d.summary), d.summary);
      assert.deepEqual(await ok(server, "GET", `/api/v1/demos/${d.name}`), scenario);
    }
    const missing = await api(server, "GET", "/api/v1/demos/no-such-demo");
    assert.equal(missing.status, 404);
    assert.equal(errorOf(missing).field, "path.name");
    assert.match(server.log(), new RegExp(`${demos.length} demos from .*assets/scenarios`));
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("a posted demo resets the session into it: trajectory, controller, ghosts, its timeline from t = 0", async () => {
  const server = await startServer(["--rate-limit", "0", "--loop-timing", "modelled"]);
  try {
    const c = await connect(server);
    await ok(server, "POST", "/api/v1/ghosts", { controller: { kind: "smc" } });
    await sleep(500);
    const before = await ok(server, "GET", "/api/v1/state");
    assert.ok(before.time > 0.3);
    const demo = await ok(server, "GET", "/api/v1/demos/dgfnc-vs-pid");
    const loaded = await ok(server, "POST", "/api/v1/session/scenario", demo);
    assert.equal(loaded.step, 0);
    assert.equal(loaded.scenario.name, "dgfnc-vs-pid");
    assert.equal(loaded.scenario.description, demo.description);
    assert.deepEqual(loaded.trajectory, demo.trajectory);
    assert.deepEqual(loaded.robots.map((r) => r.controller.kind), ["dgfnc", "pid"]);
    const ghost = loaded.robots[1].robot;
    assert.ok(ghost > 1, `a new ghost id (${ghost}): the smc ghost is gone`);
    const isEvent = (kind) => (m) => m.type === "event" && m.event.kind === kind;
    const event = await c.waitFor(isEvent("scenario_loaded"), TIMEOUT, "scenario_loaded");
    assert.equal(event.event.seq, loaded.event_seq);
    assert.deepEqual(event.event.data.scenario, { name: demo.name, title: demo.title, description: demo.description });
    const state = await ok(server, "GET", "/api/v1/state");
    assert.ok(state.time < before.time, `sim time restarted: ${state.time} s`);
    const ghosts = (await ok(server, "GET", "/api/v1/ghosts")).ghosts;
    assert.deepEqual(ghosts.map((g) => [g.robot, g.controller.kind]), [[ghost, "pid"]]);
    assert.deepEqual((await ok(server, "GET", "/api/v1/controller")).kind, "dgfnc");
    assert.deepEqual((await ok(server, "GET", "/api/v1/controller?robot=" + ghost)).params[0].kp, 0.2);
    const config = await ok(server, "GET", "/api/v1/config");
    assert.equal(config.scenario.title, demo.title);
    // its timeline: the push at t = 3 s reaches both robots (at 10× speed to get there soon)
    await ok(server, "PATCH", "/api/v1/sim", { speed: 10 });
    const fromTimeline = (m) => isEvent("change_applied")(m) && m.event.data.timeline;
    const push = await c.waitFor(fromTimeline, TIMEOUT, "the timeline's push");
    assert.equal(push.event.step, 3000);
    assert.equal(Object.keys(push.event.data.actions[0])[0], "disturbance");
    await c.waitFor(isEvent("disturbance_ended"), TIMEOUT, "the push's end");
    for (const robot of [0, ghost]) {
      const h = await ok(server, "GET", `/api/v1/history?robot=${robot}&since=3000&limit=60&fields=disturbances`);
      assert.ok(h.samples.some((s) => s.disturbances & 2), `robot ${robot} was pushed`);
    }
    await c.close();
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("a bad scenario is refused naming the field and the limit, and the session runs on unchanged", async () => {
  const server = await startServer(["--rate-limit", "0"]);
  try {
    const push = file("push");
    const cases = [
      [{ ...push, trajectory: { kind: "circle", radius: 0.5 } }, "trajectory.radius", /\(0, 0\.2\]/],
      [{ ...push, controller: { kind: "pid", params: { kp: -1 } } }, "controller.params.kp", /\[0, 1000\]/],
      [{ ...push, warm_start: { rules_file: "../../../../etc/passwd" } }, "warm_start.rules_file",
        /cannot read files on the server/],
      [{ ...push, warm_start: { learn_for: 600 } }, "warm_start.learn_for", /at most 60 s/],
      [{ ...push, robot: { payload_mass: 2 } }, "robot.payload_mass", /live session's robot has payload_mass = 0\.5/],
      [{ ...push, simulation: { control_period: 0.002 } }, "simulation.control_period",
        /must be the live session's 0\.001 s/],
      [{ ...push, ghosts: [{ controller: { kind: "lqr" } }] }, "ghosts[0].controller.kind", /lqr/],
      [{ ...push, launch: true }, "launch", /unknown field/],
      [[1, 2, 3], "scenario", /JSON object/],
    ];
    const events = async () => (await ok(server, "GET", "/api/v1/events?since=0&limit=10000")).events
      .filter((e) => e.kind !== "rule_added").length;
    const seen = await events();
    const before = await ok(server, "GET", "/api/v1/state");
    for (const [body, field, message] of cases) {
      const r = await api(server, "POST", "/api/v1/session/scenario", body);
      assert.equal(r.status, 400, `${field}: ${r.text}`);
      const e = errorOf(r);
      assert.equal(e.field, field);
      assert.match(e.message, message);
    }
    const truncated = { raw: "{\"trajectory\":", headers: { "content-type": "application/json" } };
    const cut = await api(server, "POST", "/api/v1/session/scenario", undefined, truncated);
    assert.equal(errorOf(cut).code, "invalid_json");
    assert.equal(await events(), seen, "no event: nothing changed");
    const after = await ok(server, "GET", "/api/v1/state");
    assert.ok(after.step > before.step, "the session runs on");
    assert.equal((await ok(server, "GET", "/api/v1/config")).scenario.name, "serve-default");
  } finally {
    assert.equal(await server.stop(), 0);
  }
});

test("posting a scenario is a write: token, rate limit and body limit apply", async () => {
  const token = "scenario-secret-1";
  const server = await startServer(["--token", token, "--rate-limit", "1", "--max-body", "2048"]);
  try {
    const push = file("push");
    assert.equal((await api(server, "POST", "/api/v1/session/scenario", push)).status, 401);
    assert.equal((await api(server, "POST", "/api/v1/session/scenario", push, { token: "wrong-token-1" })).status, 403);
    const big = { ...push, description: "x".repeat(4096) };
    assert.equal((await api(server, "POST", "/api/v1/session/scenario", big, { token })).status, 413);
    let statuses = [];
    for (let i = 0; i < 4; i++) {
      statuses.push((await api(server, "POST", "/api/v1/session/scenario", push, { token })).status);
    }
    assert.equal(statuses[0], 200, `${statuses}`);
    assert.ok(statuses.includes(429), `over one per second: ${statuses}`);
    await sleep(2100);
    const c = await connect(server, `?token=${token}`);
    const reply = await c.request("POST", "/api/v1/session/scenario", file("payload-step"));
    assert.equal(reply.status, 200, JSON.stringify(reply.body));
    assert.equal(reply.body.scenario.name, "payload-step");
    await c.close();
  } finally {
    assert.equal(await server.stop(), 0);
  }
});
