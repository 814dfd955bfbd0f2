// The class's challenge against a real server: every session's tuning is scored on the same
// scenario, ranked, and each result's scenario file replays under `psplab run` to the same score;
// the sessions load it live; CSV export; the teacher's right and bad bodies.
import { test, after, before } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { api, errorOf, repo, runScenario, scenarioFile, sleep, startServer, TIMEOUT } from "./lib/server.js";

const teacher = "challenge-teacher-token";
let server;
before(async () => {
  server = await startServer(["--token", teacher]);
});
after(async () => {
  assert.equal(await server.stop(), 0);
});

/** The shipped circle challenge, shortened to 8 s (two pushes) to keep the test quick. */
function challenge() {
  const c = JSON.parse(readFileSync(join(repo, "assets/challenges/circle-pushes.json"), "utf8"));
  c.duration = 8;
  c.timeline = c.timeline.filter((e) => e.time < 8);
  c.output.windows = [{ name: "all", from: 0, to: 8 }];
  return c;
}

async function results() {
  const end = Date.now() + TIMEOUT;
  for (;;) {
    const r = (await api(server, "GET", "/api/v1/challenge")).json;
    if (r.state === "done") return r;
    if (Date.now() > end) throw new Error(`still ${r.state}: ${JSON.stringify(r).slice(0, 200)}`);
    await sleep(200);
  }
}

test("every session's tuning is scored, ranked, and replays under psplab run to the same score", async () => {
  assert.equal((await api(server, "GET", "/api/v1/challenge")).json.state, "none");
  const ada = (await api(server, "POST", "/api/v1/sessions", { name: "Ada" }, { token: teacher })).json;
  const bob = (await api(server, "POST", "/api/v1/sessions", { name: "Bob" }, { token: teacher })).json;
  assert.equal((await api(server, "PATCH", `/api/v1/sessions/${ada.id}/controller`, { kind: "pid" },
    { token: ada.token })).status, 200);
  assert.equal((await api(server, "PATCH", `/api/v1/sessions/${bob.id}/controller`, { params: { k1: 60, k2: 900 } },
    { token: bob.token })).status, 200);

  const refused = await api(server, "POST", "/api/v1/challenge", { scenario: challenge() }, { token: ada.token });
  assert.equal(refused.status, 403, "a student cannot start one");
  const started = await api(server, "POST", "/api/v1/challenge", { scenario: challenge() }, { token: teacher });
  assert.equal(started.status, 202, started.text);
  assert.equal(started.json.contestants, 3);
  const r = await results();
  assert.deepEqual(r.results.map((x) => x.rank), [1, 2, 3]);
  assert.deepEqual(new Set(r.results.map((x) => x.name)), new Set(["teacher", "Ada", "Bob"]));
  for (let k = 1; k < r.results.length; ++k)
    assert.ok(r.results[k - 1].score.tool_error_rms_mm <= r.results[k].score.tool_error_rms_mm, "ranked by rms");
  const adas = r.results.find((x) => x.name === "Ada");
  assert.equal(adas.scenario.controller.kind, "pid");
  const bobs = r.results.find((x) => x.name === "Bob");
  assert.equal(bobs.scenario.timeline[0].controller.params.k1, 60);
  assert.notEqual(adas.score.tool_error_rms_mm, bobs.score.tool_error_rms_mm, "different tunings, different scores");
  for (const x of r.results) {
    assert.equal(x.score.recoveries.length, 2, "a recovery per push");
    const { dir, file } = scenarioFile(x.scenario);
    runScenario(file, dir);
    const summary = JSON.parse(readFileSync(join(dir, "summary.json"), "utf8"));
    assert.deepEqual(summary.score, x.score, `${x.name}'s scenario replays to the same score`);
  }
  // the students watch it: their sessions run the challenge's scenario from its start
  const config = (await api(server, "GET", `/api/v1/sessions/${ada.id}/config`)).json;
  assert.equal(config.scenario.name, "circle-pushes");
  assert.equal((await api(server, "GET", `/api/v1/sessions/${ada.id}/controller`)).json.kind, "pid");

  const csv = await api(server, "GET", "/api/v1/challenge?format=csv");
  assert.equal(csv.status, 200);
  assert.match(csv.headers.get("content-type"), /^text\/csv/);
  const lines = csv.text.trimEnd().split("\n");
  assert.equal(lines.length, 4);
  assert.match(lines[0], /^rank,session,name,tool_error_rms_mm,/);
  assert.match(lines[1], /^1,/);
});

test("bad challenges are refused with the field", async () => {
  const bad = async (body, field, status = 400) => {
    const r = await api(server, "POST", "/api/v1/challenge", body, { token: teacher });
    assert.equal(r.status, status, r.text);
    assert.equal(errorOf(r).field, field);
  };
  await bad({}, "scenario");
  await bad({ scenario: { ...challenge(), duration: 301 } }, "scenario.duration");
  await bad({ scenario: { ...challenge(), trajectory: { kind: "spiral" } } }, "scenario.trajectory.kind");
  await bad({ scenario: challenge(), extra: 1 }, "extra");
  assert.equal((await api(server, "POST", "/api/v1/challenge", { scenario: challenge() })).status, 401);
  assert.equal((await api(server, "GET", "/api/v1/challenge?format=xml")).status, 400);
});
