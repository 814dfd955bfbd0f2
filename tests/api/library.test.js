// The library against real `psplab serve` processes (docs/protocol.md, "The library"): save a run, a
// rule set and a session from live sessions, list, rename, download; uploads checked like any other
// input (400 naming the field); load a rule set into a session (its rule count), replay a run, fork a
// new session from a saved one at its step; delete; the rights (a student's token reads and loads
// into its own session, never saves, renames or deletes). `psplab run --save` writes the same
// library, is refused while a server holds the store, and a restart keeps every entry.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { mkdtempSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { startServer, api, errorOf, scenarioFile, binary, sleep } from "./lib/server.js";

const teacher = "teacher-token-1234";
const data = mkdtempSync(join(tmpdir(), "psplab-library-"));
let server, student;

const write = (method, path, body, token = teacher) => api(server, method, path, body, { token });
const get = async (path) => (await api(server, "GET", path)).json;
const ruleCounts = (sets) => sets.map((s) => s.rules.length);
/** Each joint's rules as centres, widths and weights (GET /controller/rules adds their firing). */
const ruleShapes = (sets) => sets.map((s) => s.rules.map(({ centre, width, weight }) => ({ centre, width, weight })));
/** A 400 (or another status) naming `field`. */
function refused(reply, status, field) {
  assert.equal(reply.status, status, reply.text);
  assert.equal(errorOf(reply).field, field, reply.text);
  return errorOf(reply);
}

const short = {
  name: "short circle",
  duration: 0.5,
  trajectory: { kind: "circle", centre: [0, 0, 0.4], radius: 0.03, period: 4 },
  controller: { kind: "dgfnc" },
};

before(async () => {
  // a body limit the socket buffers hold past: the server answers 413 before the client has sent it all
  server = await startServer(["--token", teacher, "--data", data, "--rate-limit", "0", "--loop-timing", "modelled",
    "--max-body", "65536"]);
  await sleep(1500);  // the main robot learns some rules
  // the student's robot on another circle, paused at once: its rules are not the main robot's
  const own = { ...short, trajectory: { ...short.trajectory, radius: 0.02, period: 3 } };
  const made = await write("POST", "/api/v1/sessions", { name: "Ada", from: { scenario: own } });
  assert.equal(made.status, 201, made.text);
  student = made.json;
  const paused = await write("POST", `/api/v1/sessions/${student.id}/sim/pause`, undefined, student.token);
  assert.equal(paused.status, 200, paused.text);
});
after(async () => {
  if (server) assert.equal(await server.stop(), 0);
});

test("save a run, a rule set and a session from the main session; list, get, rename, download", async () => {
  const run = await write("POST", "/api/v1/library/runs", { name: "lesson 1" });
  assert.equal(run.status, 201, run.text);
  assert.equal(run.json.kind, "runs");
  assert.equal(run.json.name, "lesson 1");
  assert.match(run.json.source, /^session main at step \d+$/);
  assert.match(run.json.created, /^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z$/);
  assert.ok(run.json.size > 100, run.text);
  const rules = await write("POST", "/api/v1/library/rules", { name: "lesson 1 rules" });
  assert.equal(rules.status, 201, rules.text);
  assert.equal(rules.json.run_id, null);
  const saved = await write("POST", "/api/v1/library/sessions", { name: "lesson 1 state" });
  assert.equal(saved.status, 201, saved.text);

  const all = await get("/api/v1/library");
  assert.deepEqual(all.runs.map((e) => e.name), ["lesson 1"]);
  assert.deepEqual(all.rules.map((e) => e.name), ["lesson 1 rules"]);
  assert.deepEqual(all.sessions.map((e) => e.name), ["lesson 1 state"]);
  assert.deepEqual(all.limits, { entries: 100, name: 80, entry_bytes: 16 << 20 });
  assert.deepEqual((await get("/api/v1/library/runs")).entries, all.runs);

  const one = await get(`/api/v1/library/runs/${run.json.id}`);
  assert.equal(one.scenario.trajectory.kind, "circle");
  assert.ok(one.summary.step > 0 && Array.isArray(one.summary.rules), JSON.stringify(one.summary));
  assert.ok(!("clients" in one.summary));
  const state = await get(`/api/v1/library/sessions/${saved.json.id}`);
  assert.equal(state.checkpoint.version, 1);
  assert.equal(state.checkpoint.step, state.step);

  const renamed = await write("PATCH", `/api/v1/library/runs/${run.json.id}`, { name: "lesson one" });
  assert.equal(renamed.status, 200, renamed.text);
  assert.equal(renamed.json.name, "lesson one");
  assert.equal(renamed.json.created, run.json.created);
  const other = await write("POST", "/api/v1/library/runs", { name: "second" });
  assert.equal(other.status, 201);
  refused(await write("PATCH", `/api/v1/library/runs/${other.json.id}`, { name: "lesson one" }), 409, "name");
  refused(await write("POST", "/api/v1/library/runs", { name: "second" }), 409, "name");
  refused(await write("PATCH", "/api/v1/library/runs/9999", { name: "x" }), 404, "path.id");

  const file = await api(server, "GET", `/api/v1/library/runs/${run.json.id}/file`);
  assert.equal(file.status, 200);
  assert.equal(file.headers.get("content-disposition"), 'attachment; filename="lesson-one.scenario.json"');
  assert.deepEqual(file.json, one.scenario);
  const rulesFile = await api(server, "GET", `/api/v1/library/rules/${rules.json.id}/file`);
  assert.equal(rulesFile.headers.get("content-disposition"), 'attachment; filename="lesson-1-rules.rules.json"');
  assert.equal(rulesFile.json.length, 3);
  const head = await api(server, "HEAD", `/api/v1/library/rules/${rules.json.id}/file`);
  assert.equal(head.status, 200);
  assert.equal(head.text, "");
});

test("uploads are checked as POST /session/scenario and PUT /controller/snapshot check them", async () => {
  const bad = { ...short, trajectory: { ...short.trajectory, radius: 0.5 } };
  const direct = refused(await write("POST", "/api/v1/session/scenario", bad), 400, "trajectory.radius");
  const upload = refused(await write("POST", "/api/v1/library/runs", { name: "bad", scenario: bad }), 400,
    "scenario.trajectory.radius");
  assert.equal(upload.message, direct.message);
  const badRules = [{ rules: [] }, { rules: [] }, { rules: [{ centre: [0], width: [1, 1], weight: 0 }] }];
  for (const rules of [badRules, [1, 2]]) {
    const put = await write("PUT", "/api/v1/controller/snapshot", { rules });
    assert.equal(put.status, 400, put.text);
    assert.match(errorOf(put).field, /^rules/);
    const upload = refused(await write("POST", "/api/v1/library/rules", { name: "bad", rules }), 400,
      errorOf(put).field);
    assert.equal(upload.message, errorOf(put).message);
  }
  const broken = await api(server, "POST", "/api/v1/library/runs", undefined, { token: teacher, raw: "{\"name\": " });
  assert.equal(errorOf(broken).code, "invalid_json");
  refused(broken, 400, "body");
  refused(await write("POST", "/api/v1/library/runs", { name: "x", scenario: short, extra: 1 }), 400, "extra");
  refused(await write("POST", "/api/v1/library/runs", { name: "x".repeat(81), scenario: short }), 400, "name");
  refused(await write("POST", "/api/v1/library/runs", { name: "a\nb", scenario: short }), 400, "name");
  refused(await write("POST", "/api/v1/library/runs", { scenario: short }), 400, "name");
  refused(await write("POST", "/api/v1/library/runs", { name: "x", scenario: short, session: "main" }), 400,
    "session");
  refused(await write("POST", "/api/v1/library/runs", { name: "x", session: "nobody" }), 404, "session");
  refused(await write("GET", "/api/v1/library/runs/abc"), 400, "path.id");
  refused(await write("GET", "/api/v1/library/tools"), 404, "path");
  const put = await write("PUT", "/api/v1/library/runs");
  assert.equal(put.status, 405);
  assert.equal(put.headers.get("allow"), "GET, HEAD, POST");

  const huge = await write("POST", "/api/v1/library/runs", { name: "huge", scenario: { ...short,
    description: "x".repeat(100000) } });
  assert.equal(huge.status, 413, "the server's body limit (--max-body 65536)");
  assert.equal(errorOf(huge).code, "body_too_large");

  const good = await write("POST", "/api/v1/library/runs", { name: "uploaded circle", scenario: short });
  assert.equal(good.status, 201, good.text);
  assert.equal(good.json.source, "upload");
  assert.deepEqual((await get(`/api/v1/library/runs/${good.json.id}`)).scenario, short);
});

test("a rule set warm-starts a session (its rule count), a run replays, a saved session forks at its step",
  async () => {
    const prefix = `/api/v1/sessions/${student.id}`;
    assert.equal((await write("POST", "/api/v1/sim/pause")).status, 200);
    const snapshot = await get("/api/v1/controller/snapshot");
    assert.ok(snapshot.every((s) => s.rules.length > 0), "the main robot learned rules");
    const rules = (await write("POST", "/api/v1/library/rules", { name: "learned on main" })).json;
    assert.deepEqual(ruleCounts((await get(`/api/v1/library/rules/${rules.id}`)).rules), ruleCounts(snapshot));

    // the student's token loads into its own session (as PUT …/controller/snapshot would)
    assert.notDeepEqual(ruleShapes(await get(`${prefix}/controller/rules`)), ruleShapes(snapshot));
    const warm = await write("POST", `/api/v1/library/rules/${rules.id}/load`, { session: student.id },
      student.token);
    assert.equal(warm.status, 200, warm.text);
    assert.ok(Number.isInteger(warm.json.step) && warm.json.event_seq > 0, warm.text);
    const loaded = await get(`${prefix}/controller/rules`);
    assert.deepEqual(ruleCounts(loaded), ruleCounts(snapshot));
    assert.deepEqual(ruleShapes(loaded), ruleShapes(snapshot));
    refused(await write("POST", `/api/v1/library/rules/${rules.id}/load`, {}, student.token), 403, "authorization");
    refused(await write("POST", "/api/v1/library/rules/9999/load", { session: student.id }), 404, "path.id");

    // replay: the session reset into the run's scenario, t = 0
    const run = (await write("POST", "/api/v1/library/runs", { name: "to replay", scenario: {
      ...short, name: "replayed", duration: 30 } })).json;
    const replay = await write("POST", `/api/v1/library/runs/${run.id}/load`, { session: student.id }, student.token);
    assert.equal(replay.status, 200, replay.text);
    assert.equal(replay.json.scenario.name, "replayed");
    assert.equal((await get(`${prefix}/config`)).scenario.name, "replayed");
    assert.equal((await get(`${prefix}/state`)).step, 0);

    // fork: a new session from the main session's saved state, at its step, paused as it was
    const mainStep = (await get("/api/v1/state")).step;
    const saved = (await write("POST", "/api/v1/library/sessions", { name: "paused main" })).json;
    assert.match(saved.source, new RegExp(`^session main at step ${mainStep}$`));
    const fork = await write("POST", "/api/v1/sessions", { name: "Grace", from: { saved: saved.id } });
    assert.equal(fork.status, 201, fork.text);
    const forked = `/api/v1/sessions/${fork.json.id}`;
    const forkedState = await get(`${forked}/state`);
    assert.equal(forkedState.step, mainStep);
    assert.equal(forkedState.paused, true);
    assert.deepEqual(await get(`${forked}/controller/rules`), await get("/api/v1/controller/rules"));
    const again = await write("POST", `/api/v1/library/sessions/${saved.id}/load`, { name: "Grace 2" });
    assert.equal(again.status, 201, again.text);
    assert.equal((await get(`/api/v1/sessions/${again.json.id}/state`)).step, mainStep);
    refused(await write("POST", "/api/v1/sessions", { name: "x", from: { saved: 9999 } }), 404, "from.saved");
    refused(await write("POST", "/api/v1/sessions", { name: "x", from: { saved: "one" } }), 400, "from.saved");
    refused(await write("POST", `/api/v1/library/sessions/${saved.id}/load`, { name: "x" }, student.token), 403,
      "authorization");
    assert.equal((await write("POST", "/api/v1/sim/resume")).status, 200);
  });

test("rights: a student's token reads but cannot save, rename or delete; no token is 401", async () => {
  const run = (await get("/api/v1/library/runs")).entries[0];
  const e = refused(await write("DELETE", `/api/v1/library/runs/${run.id}`, undefined, student.token), 403,
    "authorization");
  assert.match(e.message, new RegExp(`student session '${student.id}': changing the library needs the teacher's`));
  refused(await write("PATCH", `/api/v1/library/runs/${run.id}`, { name: "mine" }, student.token), 403,
    "authorization");
  refused(await write("POST", "/api/v1/library/runs", { name: "mine", session: student.id }, student.token), 403,
    "authorization");
  const anonymous = await api(server, "DELETE", `/api/v1/library/runs/${run.id}`);
  assert.equal(anonymous.status, 401);
  assert.equal((await api(server, "GET", `/api/v1/library/runs/${run.id}`)).status, 200, "reads are open");

  const deleted = await write("DELETE", `/api/v1/library/runs/${run.id}`);
  assert.equal(deleted.status, 200, deleted.text);
  assert.deepEqual(deleted.json, { kind: "runs", id: run.id, removed: true });
  refused(await write("DELETE", `/api/v1/library/runs/${run.id}`), 404, "path.id");
  refused(await api(server, "GET", `/api/v1/library/runs/${run.id}/file`), 404, "path.id");
});

test("psplab run --save: refused while the server holds the store; kept in its library, across a restart",
  async () => {
    const { file } = scenarioFile(short);
    const locked = spawnSync(binary, ["run", file, "--save", "cli run", "--data", data], { encoding: "utf8" });
    assert.equal(locked.status, 2, locked.stderr);
    assert.match(locked.stderr, new RegExp(`${join(data, "psplab.db").replace(/[.]/g, "\\.")}.*locked`));
    const names = (await get("/api/v1/library")).runs.map((r) => r.name);
    assert.equal((await server.stop()), 0);
    server = null;

    for (let k = 0; k < 2; ++k) {  // a second save of the same name replaces the first
      const r = spawnSync(binary, ["run", file, "--save", "cli run", "--data", data], { encoding: "utf8" });
      assert.equal(r.status, 0, r.stderr);
      const summary = JSON.parse(r.stdout);
      assert.equal(summary.saved.name, "cli run");
      assert.equal(summary.saved.data, join(data, "psplab.db"));
    }
    server = await startServer(["--token", teacher, "--data", data, "--rate-limit", "0"]);
    const library = await get("/api/v1/library");
    assert.deepEqual(library.runs.map((r) => r.name), [...names, "cli run"], "the earlier entries are kept");
    const run = library.runs.at(-1);
    assert.equal(run.source, `psplab run ${file}`);
    const rules = library.rules.find((r) => r.name === "cli run");
    assert.equal(rules.run_id, run.id);
    const saved = await get(`/api/v1/library/runs/${run.id}`);
    assert.deepEqual(saved.scenario, short);
    assert.equal(saved.summary.completed, true);
    assert.equal(typeof saved.summary.score.tool_error_rms_mm, "number");
    const learned = (await get(`/api/v1/library/rules/${rules.id}`)).rules;
    assert.deepEqual(ruleCounts(learned), saved.summary.rules);

    // a warm start from a rules file is kept as its rules, so that a live session replays it
    const out = join(mkdtempSync(join(tmpdir(), "psplab-run-")), "out");
    assert.equal(spawnSync(binary, ["run", file, "--out", out]).status, 0);
    const warm = { ...short, name: "warm", warm_start: { rules_file: join(out, "rules.json"), reset_integral: true } };
    const warmFile = scenarioFile(warm).file;
    await server.stop();
    server = null;
    const r = spawnSync(binary, ["run", warmFile, "--save", "warm run", "--data", data], { encoding: "utf8" });
    assert.equal(r.status, 0, r.stderr);
    server = await startServer(["--token", teacher, "--data", data, "--rate-limit", "0"]);
    const warmRun = (await get("/api/v1/library/runs")).entries.find((e) => e.name === "warm run");
    const stored = (await get(`/api/v1/library/runs/${warmRun.id}`)).scenario;
    assert.equal(stored.warm_start, undefined);
    assert.equal(stored.timeline[0].time, 0);
    assert.deepEqual(ruleCounts(stored.timeline[0].rules), saved.summary.rules, "the rules the first run learned");
    assert.ok(stored.timeline[0].rules.every((set) => set.integral === 0), "reset_integral");
    const replay = await write("POST", `/api/v1/library/runs/${warmRun.id}/load`, {});
    assert.equal(replay.status, 200, replay.text);
    assert.equal((await get("/api/v1/config")).scenario.name, "warm");

    const bad = spawnSync(binary, ["run", file, "--save", ""], { encoding: "utf8" });
    assert.equal(bad.status, 2);
    assert.match(bad.stderr, /--save/);
  });

test("at most 100 entries of a kind: the next save is 409 naming the kind, psplab run --save is refused too",
  async () => {
    const have = (await get("/api/v1/library/runs")).entries.length;
    for (let k = have; k < 100; ++k) {
      const r = await write("POST", "/api/v1/library/runs", { name: `filler ${k}`, scenario: short });
      assert.equal(r.status, 201, r.text);
    }
    const e = refused(await write("POST", "/api/v1/library/runs", { name: "one too many", scenario: short }), 409,
      "runs");
    assert.match(e.message, /at most 100 runs/);
    refused(await write("POST", "/api/v1/library/runs", { name: "one too many" }), 409, "runs");
    assert.equal((await write("POST", "/api/v1/library/rules", { name: "rules still fit" })).status, 201);
    await server.stop();
    server = null;
    const { file } = scenarioFile(short);
    const full = spawnSync(binary, ["run", file, "--save", "one too many", "--data", data], { encoding: "utf8" });
    assert.equal(full.status, 2, full.stderr);
    assert.match(full.stderr, /--save: .*psplab\.db holds 100 runs already/);
    const replace = spawnSync(binary, ["run", file, "--save", "cli run", "--data", data], { encoding: "utf8" });
    assert.equal(replace.status, 0, "a name it holds is replaced: " + replace.stderr);
    server = await startServer(["--token", teacher, "--data", data, "--rate-limit", "0"]);
    assert.equal((await get("/api/v1/library/runs")).entries.length, 100);
  });
