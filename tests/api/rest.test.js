// Every REST endpoint's success and error paths against one loopback server (writes open).
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, errorOf, sleep } from "./lib/server.js";

let server;
before(async () => {
  server = await startServer(["--rate-limit", "0", "--max-body", "65536"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

const circle = { kind: "circle", centre: [0, 0, 0.4], radius: 0.02, period: 4 };

/** Asserts a change reply: the step it took effect at. */
function assertChange(res) {
  assert.equal(res.status, 200, res.text);
  assert.ok(Number.isInteger(res.json.step) && res.json.step >= 0, res.text);
  assert.equal(typeof res.json.time, "number");
  assert.ok(Number.isInteger(res.json.event_seq), res.text);
  return res.json;
}

test("GET /state: the newest sample of the main robot", async () => {
  await sleep(200);
  const r = await api(server, "GET", "/api/v1/state");
  assert.equal(r.status, 200);
  assert.match(r.headers.get("content-type"), /application\/json/);
  assert.ok(r.json.step > 0);
  assert.equal(r.json.paused, false);
  assert.equal(r.json.robots[0].robot, 0);
  const sample = r.json.robots[0].sample;
  assert.ok(["tool_x", "tool_y", "tool_z"].every((k) => typeof sample[k] === "number"), JSON.stringify(sample));
});

test("HEAD answers like GET without a body", async () => {
  const res = await fetch(server.origin + "/api/v1/state", { method: "HEAD" });
  assert.equal(res.status, 200);
  assert.ok(Number(res.headers.get("content-length")) > 0);
  assert.equal((await res.text()).length, 0);
});

test("GET /config, /schema, /healthz, /sim", async () => {
  const config = await api(server, "GET", "/api/v1/config");
  assert.equal(config.status, 200);
  assert.equal(config.json.trajectory.kind, "circle");
  assert.equal(config.json.simulation.loop_timing, "measured");
  assert.ok("robot" in config.json);
  const schema = await api(server, "GET", "/api/v1/schema");
  assert.ok(schema.json.controllers.dgfnc.some((p) => p.name === "k1"));
  assert.ok(schema.json.trajectories.includes("helix"));
  const health = await api(server, "GET", "/api/v1/healthz");
  assert.equal(health.json.status, "ok");
  // where Kubernetes probes and Prometheus look by default
  const rootHealth = await api(server, "GET", "/healthz");
  assert.equal(rootHealth.status, 200);
  assert.equal(rootHealth.json.status, "ok");
  assert.equal(rootHealth.json.session, health.json.session);
  const rootMetrics = await api(server, "GET", "/metrics");
  assert.equal(rootMetrics.status, 200);
  assert.match(rootMetrics.text, /^# HELP psplab_/m);
  assert.equal((await api(server, "POST", "/healthz")).status, 405);
  const sim = await api(server, "GET", "/api/v1/sim");
  assert.equal(sim.json.speed, 1);
});

test("unknown endpoints are 404, wrong methods 405 with Allow", async () => {
  const missing = await api(server, "GET", "/api/v1/nothing");
  assert.equal(missing.status, 404);
  assert.equal(errorOf(missing).field, "path");
  const wrong = await api(server, "DELETE", "/api/v1/state");
  assert.equal(wrong.status, 405);
  assert.match(wrong.headers.get("allow"), /GET/);
  assert.equal(errorOf(wrong).code, "method_not_allowed");
  const post = await api(server, "POST", "/api/v1/trajectory", circle);
  assert.equal(post.status, 405);
  assert.match(post.headers.get("allow"), /PUT/);
});

test("GET /history: JSON, field selection, CSV, errors", async () => {
  const all = await api(server, "GET", "/api/v1/history?since=0&limit=5");
  assert.equal(all.status, 200);
  assert.equal(all.json.samples.length, 5);
  const steps = all.json.samples.map((s) => s.step);
  assert.deepEqual(steps, [...steps].sort((a, b) => a - b));
  assert.equal(all.json.next_step, steps[4] + 1);
  const some = await api(server, "GET", `/api/v1/history?since=${steps[0]}&limit=3&fields=tool_error,rules_1`);
  assert.deepEqual(Object.keys(some.json.samples[0]).sort(), ["robot", "rules_1", "step", "tool_error"]);
  const decimated = await api(server, "GET", "/api/v1/history?since=0&limit=4&decimation=10");
  assert.ok(decimated.json.samples.every((s) => s.step % 10 === 0));
  const csv = await api(server, "GET", "/api/v1/history?since=0&limit=3&format=csv");
  assert.match(csv.headers.get("content-type"), /text\/csv/);
  const lines = csv.text.trimEnd().split("\n");
  assert.ok(lines[0].startsWith("step,time,tool_des_x,"), lines[0]);
  assert.equal(lines.length, 4);
  for (const [query, field, status] of [
    ["fields=nope", "query.fields", 400],
    ["format=xml", "query.format", 400],
    ["limit=0", "query.limit", 400],
    ["since=-1", "query.since", 400],
    ["since=abc", "query.since", 400],
    ["robot=9", "query.robot", 404],
  ]) {
    const bad = await api(server, "GET", `/api/v1/history?${query}`);
    assert.equal(bad.status, status, query);
    assert.equal(errorOf(bad).field, field, query);
  }
});

test("GET/PUT /trajectory: switch, unreachable refused naming where, bad kind", async () => {
  const now = await api(server, "GET", "/api/v1/trajectory");
  assert.equal(now.json.kind, "circle");
  const change = assertChange(await api(server, "PUT", "/api/v1/trajectory", circle));
  assert.ok(change.step > 0);
  const after = await api(server, "GET", "/api/v1/trajectory");
  assert.equal(after.json.radius, 0.02);
  const far = await api(server, "PUT", "/api/v1/trajectory", { ...circle, radius: 0.15 });
  assert.equal(far.status, 400);
  assert.match(errorOf(far).message, /t = .* s|workspace|reach/i);
  const kind = await api(server, "PUT", "/api/v1/trajectory", { kind: "spiral" });
  assert.equal(kind.status, 400);
  assert.match(errorOf(kind).field, /kind/);
});

test("GET/PATCH /controller: all joints, one joint, refusals", async () => {
  const get = await api(server, "GET", "/api/v1/controller");
  assert.equal(get.json.kind, "dgfnc");
  assert.equal(get.json.params.length, 3);
  assertChange(await api(server, "PATCH", "/api/v1/controller", { params: { k1: 5 } }));
  assertChange(await api(server, "PATCH", "/api/v1/controller", { joint: 1, params: { k1: 6 } }));
  const now = await api(server, "GET", "/api/v1/controller");
  assert.deepEqual(now.json.params.map((p) => p.k1), [5, 6, 5]);
  const bad = await api(server, "PATCH", "/api/v1/controller", { params: { k1: -1 } });
  assert.equal(bad.status, 400);
  assert.equal(errorOf(bad).code, "invalid_field", "the code docs/protocol.md names");
  assert.equal(errorOf(bad).field, "params.k1", "the path in the body");
  const applied = await api(server, "POST", "/api/v1/actions", { controller: { params: { k1: -1 } } });
  assert.equal(errorOf(applied).field, "controller.params.k1");
  const unknown = await api(server, "PATCH", "/api/v1/controller", { gains: {} });
  assert.equal(unknown.status, 400);
  assert.match(errorOf(unknown).field, /gains/);
  const ghost = await api(server, "GET", "/api/v1/controller?robot=7");
  assert.equal(ghost.status, 404);
});

test("a body nested 10 000 levels deep is refused and the server stays up", async () => {
  const body = "[".repeat(10000) + "]".repeat(10000);
  const r = await fetch(server.origin + "/api/v1/controller", {
    method: "PATCH", headers: { "Content-Type": "application/json" }, body });
  assert.equal(r.status, 400);
  const e = (await r.json()).error;
  assert.equal(e.field, "body");
  assert.match(e.message, /nests deeper than 64/);
  assert.equal((await api(server, "GET", "/api/v1/healthz")).json.status, "ok");
});

test(
  "PATCH /controller with a preset: the paper's controller on one joint, then everywhere, then the defaults",
  async () => {
    const schema = (await api(server, "GET", "/api/v1/schema")).json;
    const paper = schema.presets.dgfnc.find((p) => p.name === "paper").params;
    const defaults = schema.presets.dgfnc.find((p) => p.name === "default").params;
    assert.equal(paper.D1, 0.01);
    assert.ok(defaults.D1 > paper.D1, "the default supervisor gain is above the paper's");
    const before = (await api(server, "GET", "/api/v1/controller")).json.params;
    assertChange(await api(server, "PATCH", "/api/v1/controller", { joint: 2, preset: "paper" }));
    let params = (await api(server, "GET", "/api/v1/controller")).json.params;
    assert.deepEqual(params.slice(0, 2), before.slice(0, 2), "joints 1 and 2 unchanged");
    assert.equal(params[2].D1, paper.D1);
    assert.equal(params[2].xi_max, 0);
    assertChange(await api(server, "PATCH", "/api/v1/controller", { preset: "paper", params: { k1: 50 } }));
    params = (await api(server, "GET", "/api/v1/controller")).json.params;
    for (const p of params) {
      for (const [name, value] of Object.entries(paper))
        if (name !== "k1") assert.equal(p[name], value, name);
      assert.equal(p.k1, 50, "params after the preset override it");
    }
    const unknown = await api(server, "PATCH", "/api/v1/controller", { preset: "fast" });
    assert.equal(unknown.status, 400);
    assert.match(errorOf(unknown).field, /preset/);
    assert.match(errorOf(unknown).message, /default, paper/);
    const pid = await api(server, "PATCH", "/api/v1/controller", { kind: "pid", preset: "paper" });
    assert.equal(pid.status, 400);
    assert.match(errorOf(pid).field, /preset/);
    assertChange(await api(server, "PATCH", "/api/v1/controller", { preset: "default" }));
    params = (await api(server, "GET", "/api/v1/controller")).json.params;
    for (const p of params)
      for (const [name, value] of Object.entries(defaults)) assert.equal(p[name], value, name);
  });

test("GET /controller/rules, GET/PUT /controller/snapshot", async () => {
  const rules = await api(server, "GET", "/api/v1/controller/rules");
  assert.equal(rules.status, 200, rules.text);
  const snapshot = await api(server, "GET", "/api/v1/controller/snapshot");
  assert.equal(snapshot.status, 200);
  assert.equal(snapshot.json.length, 3);
  assertChange(await api(server, "PUT", "/api/v1/controller/snapshot", snapshot.json));
  assertChange(await api(server, "PUT", "/api/v1/controller/snapshot", { rules: snapshot.json }));
  const bad = await api(server, "PUT", "/api/v1/controller/snapshot", [1, 2]);
  assert.equal(bad.status, 400);
  errorOf(bad);
  const robot = await api(server, "GET", "/api/v1/controller/rules?robot=abc");
  assert.equal(robot.status, 400);
  assert.equal(errorOf(robot).field, "query.robot");
});

test("POST/GET/DELETE /disturbances", async () => {
  const push = { channel: "tool_force", profile: "step", force: [0, 0, 0.5], duration: 0.2 };
  const added = assertChange(await api(server, "POST", "/api/v1/disturbances", push));
  assert.ok(Number.isInteger(added.id) && added.id >= 1, JSON.stringify(added));
  const list = await api(server, "GET", "/api/v1/disturbances");
  const mine = list.json.disturbances.find((d) => d.id === added.id);
  assert.ok(mine, list.text);
  assert.equal(mine.value.channel, "tool_force");
  assertChange(await api(server, "DELETE", `/api/v1/disturbances/${added.id}`));
  const gone = await api(server, "DELETE", "/api/v1/disturbances/9999");
  assert.equal(gone.status, 404);
  const word = await api(server, "DELETE", "/api/v1/disturbances/abc");
  assert.equal(word.status, 400);
  assert.equal(errorOf(word).field, "path.id");
  const bad = await api(server, "POST", "/api/v1/disturbances", { ...push, channel: "gravity" });
  assert.equal(bad.status, 400);
  assert.match(errorOf(bad).field, /channel/);
  assertChange(await api(server, "DELETE", "/api/v1/disturbances"));
});

test("POST /sim/*, PATCH /sim: pause, step only while paused, speed, reset", async () => {
  const running = await api(server, "POST", "/api/v1/sim/step", { steps: 5 });
  assert.equal(running.status, 409);
  assert.equal(errorOf(running).code, "conflict");
  const paused = assertChange(await api(server, "POST", "/api/v1/sim/pause"));
  const stepped = assertChange(await api(server, "POST", "/api/v1/sim/step", { steps: 25 }));
  assert.equal(stepped.robots[0].sample.step + 1, stepped.step);
  assert.ok(stepped.step >= paused.step + 25);
  const again = assertChange(await api(server, "POST", "/api/v1/sim/step", {}));
  assert.equal(again.step, stepped.step + 1);
  for (const body of [{ steps: 0 }, { steps: 1.5 }, { steps: 1e9 }, { count: 3 }]) {
    const bad = await api(server, "POST", "/api/v1/sim/step", body);
    assert.equal(bad.status, 400, JSON.stringify(body));
    assert.ok(errorOf(bad).field, JSON.stringify(body));
  }
  assertChange(await api(server, "PATCH", "/api/v1/sim", { speed: 2 }));
  assert.equal((await api(server, "GET", "/api/v1/sim")).json.speed, 2);
  const fast = await api(server, "PATCH", "/api/v1/sim", { speed: 100 });
  assert.equal(fast.status, 400);
  assert.equal(errorOf(fast).field, "speed");
  assertChange(await api(server, "PATCH", "/api/v1/sim", { speed: "max" }));
  assert.equal((await api(server, "GET", "/api/v1/sim")).json.speed, "max");
  assertChange(await api(server, "PATCH", "/api/v1/sim", { speed: 1 }));
  assertChange(await api(server, "POST", "/api/v1/sim/resume"));
  assert.equal((await api(server, "GET", "/api/v1/sim")).json.paused, false);
  const bodyOnPause = await api(server, "POST", "/api/v1/sim/pause", { now: true });
  assert.equal(bodyOnPause.status, 400);
  const reset = assertChange(await api(server, "POST", "/api/v1/sim/reset"));
  assert.ok(reset.step <= 5, JSON.stringify(reset));
});

test("POST/GET/DELETE /ghosts: at most three", async () => {
  const first = assertChange(await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } }));
  assert.ok(first.robot >= 1);
  const list = await api(server, "GET", "/api/v1/ghosts");
  assert.equal(list.json.ghosts.length, 1);
  assert.equal(list.json.ghosts[0].controller.kind, "pid");
  await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "smc" } });
  await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "dgfnc", params: { k1: 4 } } });
  const fourth = await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid" } });
  assert.equal(fourth.status, 409);
  const badKind = await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "magic" } });
  assert.equal(badKind.status, 400);
  const state = await api(server, "GET", "/api/v1/state");
  assert.equal(state.json.robots.length, 4);
  for (const g of (await api(server, "GET", "/api/v1/ghosts")).json.ghosts)
    assertChange(await api(server, "DELETE", `/api/v1/ghosts/${g.robot}`));
  const again = await api(server, "DELETE", `/api/v1/ghosts/${first.robot}`);
  assert.equal(again.status, 404);
});

test("GET /session/scenario and GET /events", async () => {
  const scenario = await api(server, "GET", "/api/v1/session/scenario");
  assert.equal(scenario.status, 200);
  assert.ok(scenario.json.trajectory && scenario.json.controller, scenario.text);
  const events = await api(server, "GET", "/api/v1/events?since=0");
  assert.equal(events.status, 200);
  const seqs = events.json.events.map((e) => e.seq);
  assert.ok(seqs.length > 5);
  seqs.forEach((s, i) => i && assert.equal(s, seqs[i - 1] + 1));
  assert.ok(events.json.events.some((e) => e.kind === "change_applied"));
  assert.ok(events.json.events.some((e) => e.kind === "paused"));
  const later = await api(server, "GET", `/api/v1/events?since=${seqs.at(-2)}`);
  assert.equal(later.json.events[0].seq, seqs.at(-1));
});

test("GET /metrics: Prometheus text", async () => {
  const m = await api(server, "GET", "/api/v1/metrics");
  assert.equal(m.status, 200);
  assert.match(m.headers.get("content-type"), /text\/plain/);
  for (const name of [
    "psplab_loop_period_jitter_seconds_bucket{le=\"+Inf\"}",
    "psplab_loop_overruns_total",
    "psplab_loop_period_jitter_p99_seconds",
    "psplab_loop_period_jitter_p999_seconds",
    "psplab_loop_period_jitter_max_seconds",
    "psplab_loop_spin_seconds_total",
    "psplab_loop_cpu_seconds_total",
    "psplab_loop_step_compute_seconds_count",
    "psplab_ws_clients",
    "psplab_ws_frames_sent_total",
    "psplab_ws_frames_dropped_total",
    "psplab_http_requests_total{status=\"200\"}",
    "psplab_http_requests_total{status=\"404\"}",
  ])
    assert.ok(m.text.includes(name), name);
});

test("bodies: 415 not JSON, 400 malformed JSON, 413 too large", async () => {
  const text =
    await api(server, "PATCH", "/api/v1/sim", undefined, { raw: "speed=2", headers: { "content-type": "text/plain" } });
  assert.equal(text.status, 415);
  assert.equal(errorOf(text).code, "unsupported_media_type");
  const broken = await api(
    server, "PATCH", "/api/v1/sim", undefined,
    { raw: "{\"speed\": ", headers: { "content-type": "application/json" } });
  assert.equal(broken.status, 400);
  assert.equal(errorOf(broken).code, "invalid_json");
  const big = await api(server, "PUT", "/api/v1/trajectory", { kind: "waypoints", pad: "x".repeat(100000) });
  assert.equal(big.status, 413);
  assert.equal(errorOf(big).code, "body_too_large");
  const ok = await api(server, "GET", "/api/v1/healthz");
  assert.equal(ok.status, 200);
});

test("refusals are logged with the client", async () => {
  await api(server, "GET", "/api/v1/nothing-here");
  await sleep(100);
  assert.match(server.log(), /refused GET \/api\/v1\/nothing-here from 127\.0\.0\.1:\d+: 404/);
});
