// Bar `restart-restores`: real `psplab serve` processes on one --data folder. A session with changed
// gains and learned rules, SIGTERM, a restart on the same folder: the same gains, rules and step, the
// students' sessions with their names and tokens, the class link and the gains lock. SIGKILL loses at
// most the checkpoint interval (1 s of simulated time). A corrupt or locked database file stops the
// start with an error naming it, never a silent fresh start.
import { test } from "node:test";
import assert from "node:assert/strict";
import { mkdtempSync, writeFileSync, statSync } from "node:fs";
import { spawnSync } from "node:child_process";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { startServer, api, sleep } from "./lib/server.js";

const teacher = "teacher-token-1234";
const freshData = () => mkdtempSync(join(tmpdir(), "psplab-restart-"));
const serve = (data, more = []) => startServer(["--token", teacher, "--data", data, "--rate-limit", "0", ...more]);
const write = (server, method, path, body, token = teacher) => api(server, method, path, body, { token });
const get = async (server, path) => (await api(server, "GET", path)).json;
/** What must come back: step, gains and rules of a session (paused, so that they hold still). */
const picture = async (server, prefix) => ({
  step: (await get(server, `${prefix}/state`)).step,
  controller: await get(server, `${prefix}/controller`),
  rules: (await get(server, `${prefix}/controller/rules`)).map((j) => j.rules),
  trajectory: await get(server, `${prefix}/trajectory`),
});

test("SIGTERM, then a restart on the same folder: gains, rules, step, students, tokens and the class come back",
  async () => {
    const data = freshData();
    let server = await serve(data);
    const link = await server.classLink();
    assert.equal((await write(server, "PATCH", "/api/v1/controller", { params: { k1: 31, k2: 260 } })).status, 200);
    assert.equal((await write(server, "PUT", "/api/v1/trajectory", { kind: "helix" })).status, 200);
    await sleep(2500);  // learns rules on the new path
    const student = (await write(server, "POST", "/api/v1/sessions", { name: "Ada" })).json;
    const other = (await write(server, "POST", "/api/v1/sessions", { name: "Grace" })).json;
    const prefix = `/api/v1/sessions/${student.id}`;
    assert.equal((await write(server, "PATCH", `${prefix}/controller`, { params: { k2: 333 } }, student.token)).status,
      200);
    assert.equal((await write(server, "PATCH", "/api/v1/sessions", { gains_locked: true })).status, 200);
    for (const p of ["/api/v1", prefix, `/api/v1/sessions/${other.id}`])
      assert.equal((await write(server, "POST", `${p}/sim/pause`)).status, 200);
    const before = { main: await picture(server, "/api/v1"), student: await picture(server, prefix) };
    assert.ok(before.main.rules.every((rules) => rules.length > 0), "rules were learned");
    assert.ok(before.main.step > 1000);
    assert.equal(await server.stop("SIGTERM"), 0);
    assert.match(server.log(), /final checkpoint of 3 sessions written to .*psplab\.db/);

    server = await serve(data);
    try {
      assert.match(server.log(), /restored the main session at step \d+ and 2 student sessions/);
      assert.deepEqual(await picture(server, "/api/v1"), before.main, "main: step, gains, rules, trajectory");
      assert.deepEqual(await picture(server, prefix), before.student, "the student's session, likewise");
      const code = (url) => new URL(url).searchParams.get("class");
      assert.equal(code(await server.classLink()), code(link), "the same class code (the port is a new one)");
      const listed = (await get(server, "/api/v1/sessions")).sessions;
      assert.deepEqual(listed.map((s) => [s.id, s.name]),
        [["main", "teacher"], [student.id, "Ada"], [other.id, "Grace"]]);
      assert.equal((await get(server, "/api/v1/sessions")).gains_locked, true, "the gains lock");
      // the student's token (kept only as a hash) still writes its own session, and only that one
      assert.equal((await write(server, "POST", `${prefix}/sim/resume`, undefined, student.token)).status, 200);
      assert.equal((await write(server, "POST", `/api/v1/sessions/${other.id}/sim/resume`, undefined, student.token))
        .status, 403);
      assert.equal((await write(server, "POST", `${prefix}/sim/pause`, undefined, "0".repeat(32))).status, 403);
    } finally {
      assert.equal(await server.stop("SIGTERM"), 0);
    }
  });

test("a paused session comes back with its last sample and its pending timeline, main and student alike",
  async () => {
    const data = freshData();
    let server = await serve(data, ["--paused", "--loop-timing", "modelled"]);
    const scenario = {
      name: "later", trajectory: { kind: "circle" }, controller: { kind: "dgfnc" },
      timeline: [
        { time: 4, disturbance: { channel: "tool_force", profile: "impulse", force: [40, 0, 0], duration: 0.05 } },
        { time: 5, payload: 1.5 },
      ],
    };
    assert.equal((await write(server, "POST", "/api/v1/session/scenario", scenario)).status, 200);
    const student = (await write(server, "POST", "/api/v1/sessions", { name: "Ada" })).json;  // a fork: its timeline
    const prefixes = ["/api/v1", `/api/v1/sessions/${student.id}`];
    for (const p of prefixes) {
      assert.equal((await write(server, "POST", `${p}/sim/pause`)).status, 200);
      assert.equal((await write(server, "POST", `${p}/sim/step`, { steps: 1800 })).status, 200);
    }
    // the sample as the simulation left it (wall_ns: the time it was published, a new one after the restart)
    const lastSample = async (p) => {
      const { wall_ns: published, ...sample } = (await get(server, `${p}/state`)).robots[0].sample ?? {};
      assert.ok(published > 0, `${p}: a sample was published`);
      return sample;
    };
    const before = await Promise.all(prefixes.map(lastSample));
    assert.equal(await server.stop("SIGTERM"), 0);

    server = await serve(data, ["--loop-timing", "modelled"]);
    try {
      for (const [k, p] of prefixes.entries()) {
        assert.equal((await get(server, `${p}/state`)).paused, true);
        assert.deepEqual(await lastSample(p), before[k], `${p}: the last sample, before anyone resumes`);
        assert.equal((await write(server, "POST", `${p}/sim/step`, { steps: 3500 })).status, 200);
        const events = (await get(server, `${p}/events?since=0`)).events;
        const applied = events.filter((e) => e.kind === "change_applied" && e.data.timeline)
          .map((e) => [Math.round(e.time), Object.keys(e.data.actions[0])[0]]);
        assert.deepEqual(applied, [[4, "disturbance"], [5, "payload"]], `${p}: the timeline after the restart`);
      }
    } finally {
      assert.equal(await server.stop("SIGTERM"), 0);
    }
  });

test("SIGKILL loses at most the checkpoint interval (1 s of simulated time)", async () => {
  const data = freshData();
  let server = await serve(data);
  await sleep(3000);
  const last = (await get(server, "/api/v1/state")).step;
  await server.stop("SIGKILL");
  server = await serve(data);
  try {
    const restored = Number(server.log().match(/restored the main session at step (\d+)/)?.[1]);
    assert.ok(restored >= last - 1000, `restored at step ${restored}, killed after step ${last}`);
    assert.ok(restored <= last + 200, `restored at step ${restored}: not after the kill (${last} + a request)`);
  } finally {
    assert.equal(await server.stop("SIGTERM"), 0);
  }
});

test("a corrupt or locked database file stops the start with an error naming it", async () => {
  const corrupt = freshData();
  const file = join(corrupt, "psplab.db");
  writeFileSync(file, "x".repeat(8192));
  await assert.rejects(serve(corrupt), (e) => {
    assert.match(e.message, /exited with 2/);
    assert.ok(e.message.includes(file), e.message);
    assert.match(e.message, /not a psplab database or is corrupt/);
    return true;
  });
  assert.equal(statSync(file).size, 8192, "the file is left as it was");

  const data = freshData();
  const first = await serve(data);
  try {
    await assert.rejects(serve(data), (e) => {
      assert.ok(e.message.includes(join(data, "psplab.db")), e.message);
      assert.match(e.message, /locked by another process/);
      return true;
    });
    assert.equal((await api(first, "GET", "/api/v1/healthz")).status, 200, "the first server goes on");
  } finally {
    assert.equal(await first.stop(), 0);
  }
});

test("an empty or half-made store stops the start naming the file and what is wrong", async () => {
  const empty = freshData();
  const file = join(empty, "psplab.db");
  writeFileSync(file, "");
  await assert.rejects(serve(empty), (e) => {
    assert.match(e.message, /exited with 2/);
    assert.ok(e.message.includes(file), e.message);
    assert.match(e.message, /is empty \(0 bytes\)/);
    return true;
  });
  assert.equal(statSync(file).size, 0, "the file is left as it was");

  // a store whose user_version says 3 but that lacks a table
  const half = freshData();
  const first = await serve(half);
  await first.stop();
  const sqlite = spawnSync("sqlite3", [join(half, "psplab.db"), "DROP TABLE library_rules;"]);
  assert.equal(sqlite.error, undefined, "the sqlite3 shell (scripts/install-deps.sh installs it)");
  assert.equal(sqlite.status, 0, String(sqlite.stderr));
  await assert.rejects(serve(half), (e) => {
    assert.match(e.message, /exited with 2/);
    assert.match(e.message, /table 'library_rules' that this file lacks/);
    return true;
  });
});
