// Branching from the past against a real server in real time, under the live server's measured loop
// timing: a session that changed gains, took a push and got a ghost is branched at a past step; the
// branch starts there, paused, and its first step equals the original's recorded sample at that step
// bit for bit (every field but the wall-clock compute time), for the main robot and the ghost. A step
// outside the past, bad `at_step`s and other sessions' students are refused naming the field.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api, errorOf, sleep } from "./lib/server.js";

const teacher = "teacher-token-branch";
let server;
before(async () => {
  server = await startServer(["--token", teacher, "--rate-limit", "0"]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

const write = (method, path, body, token = teacher) => api(server, method, path, body, { token });

/** Waits until the session at `prefix` is at step `steps`. */
async function ranTo(prefix, steps) {
  for (let k = 0; k < 120; ++k) {
    const sim = (await api(server, "GET", `${prefix}/sim`)).json;
    if (sim.step >= steps) return sim;
    await sleep(250);
  }
  throw new Error(`${prefix} did not reach step ${steps}`);
}

/** The ring's sample of `robot` at `step`, at full precision. */
async function sampleAt(prefix, step, robot = 0) {
  const r = await api(server, "GET", `${prefix}/history?since=${step}&limit=1&robot=${robot}`);
  assert.equal(r.status, 200, r.text);
  assert.equal(r.json.samples[0]?.step, step, `${prefix} robot ${robot} has step ${step}`);
  return r.json.samples[0];
}

function assertSameSample(branch, original, what) {
  for (const [field, value] of Object.entries(original)) {
    if (field === "compute_time" || field === "wall_ns") continue;  // wall-clock of that step, not state
    assert.deepEqual(branch[field], value, `${what}: ${field}`);
  }
}

test("a branch at a past step starts there and steps on as the original did, bit for bit", async () => {
  await ranTo("/api/v1", 1200);
  assert.equal((await write("PATCH", "/api/v1/controller", { params: { k1: 33 } })).status, 200);
  const push = { channel: "tool_force", profile: "impulse", force: [0.3, 0, 0], duration: 0.02 };
  assert.equal((await write("POST", "/api/v1/disturbances", push)).status, 200);
  const ghost = await write("POST", "/api/v1/ghosts", { controller: { kind: "pid" } });
  assert.equal(ghost.status, 200, ghost.text);
  const ghostId = ghost.json.robot;
  const added = (await api(server, "GET", "/api/v1/sim")).json.step;
  const now = await ranTo("/api/v1", added + 2500);
  assert.ok(now.past, "the past is reported");
  assert.ok(now.past.first_step <= added - 1000, JSON.stringify(now.past));
  assert.ok(now.past.last_step >= added + 2000, JSON.stringify(now.past));
  assert.ok(now.past_bytes > 0);

  for (const at of [added - 700, added + 1234]) {
    const from = { session: "main", at_step: at };
    const made = await write("POST", "/api/v1/sessions", { name: `branch at ${at}`, from });
    assert.equal(made.status, 201, made.text);
    const prefix = `/api/v1/sessions/${made.json.id}`;
    const sim = (await api(server, "GET", `${prefix}/sim`)).json;
    assert.equal(sim.step, at);
    assert.equal(sim.paused, true, "a branch waits at its step");
    const stepped = await write("POST", `${prefix}/sim/step`, { steps: 1 }, made.json.token);
    assert.equal(stepped.status, 200, stepped.text);
    assertSameSample(await sampleAt(prefix, at), await sampleAt("/api/v1", at), `main robot at ${at}`);
    const ghosts = (await api(server, "GET", `${prefix}/ghosts`)).json;
    if (at > added) {
      assert.deepEqual(ghosts.ghosts.map((g) => g.robot), [ghostId], "the ghost keeps its id");
      assertSameSample(await sampleAt(prefix, at, ghostId), await sampleAt("/api/v1", at, ghostId), `ghost at ${at}`);
      assert.equal((await api(server, "GET", `${prefix}/controller`)).json.params[0].k1, 33);
    } else {
      assert.equal(ghosts.ghosts.length, 0, "no ghost yet at that step");
    }
    assert.equal((await write("DELETE", prefix)).status, 200);
  }
});

test("a step outside the past, or not a step, is refused naming from.at_step", async () => {
  const { step } = (await api(server, "GET", "/api/v1/sim")).json;
  const branch = (at) => write("POST", "/api/v1/sessions", { name: "b", from: { session: "main", at_step: at } });
  const late = await branch(step + 100000);
  assert.equal(late.status, 404, late.text);
  assert.equal(errorOf(late).field, "from.at_step");
  assert.match(errorOf(late).message, /the past holds steps \d+ to \d+/);
  for (const bad of [-1, 1.5, "100", null]) {
    const r = await branch(bad);
    assert.equal(r.status, 400, `${bad}: ${r.text}`);
    assert.equal(errorOf(r).field, "from.at_step");
  }
  const odd = await write("POST", "/api/v1/sessions", { name: "b", from: { session: "main", at_step: 5, x: 1 } });
  assert.equal(odd.status, 400);
  assert.equal(errorOf(odd).field, "from");
});

test("a student branches its own session with its token, and no other", async () => {
  const student = await write("POST", "/api/v1/sessions", { name: "Ada" });
  assert.equal(student.status, 201, student.text);
  const prefix = `/api/v1/sessions/${student.json.id}`;
  const { step: forkedAt } = (await api(server, "GET", `${prefix}/sim`)).json;
  const { past } = await ranTo(prefix, forkedAt + 1500);
  const at = past.first_step + 100;  // its past starts where it was forked from the main session
  const own = await write("POST", "/api/v1/sessions",
    { name: "Ada's branch", from: { session: student.json.id, at_step: at } }, student.json.token);
  assert.equal(own.status, 201, own.text);
  assert.equal((await api(server, "GET", `/api/v1/sessions/${own.json.id}/sim`)).json.step, at);
  const other = await write("POST", "/api/v1/sessions",
    { name: "not hers", from: { session: "main", at_step: at } }, student.json.token);
  assert.equal(other.status, 403, other.text);
  assert.equal(errorOf(other).field, "authorization");
});
