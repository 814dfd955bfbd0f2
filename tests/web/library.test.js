// The panel's Library section against a real `psplab serve` (docs/protocol.md, "The library"): save
// this run, its rules and the session under a typed name; upload a scenario file (a bad one shows the
// server's error naming the field) and a rules file; rename, download, warm-start from a rule set,
// replay a run, fork a saved session into a new one, delete; each checked through the REST API.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { api } from "../api/lib/server.js";
import { startDashboard, openPage, screenshot, snapshot, until, unexpectedProblems } from "./lib/browser.js";

let session, server, page;
before(async () => {
  session = await startDashboard(["--rate-limit", "0", "--loop-timing", "modelled"]);
  ({ server, page } = session);
  await until(page, async () => (await snapshot(page)).writable && (await page.$('[data-section="library"]')),
    "the panel with its library");
  await until(page, async () => (await snapshot(page)).time > 1, "a second of simulation");
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

const library = async () => (await api(server, "GET", "/api/v1/library")).json;
const entry = (kind, name) => `[data-entry^="${kind}/"][data-name="${name}"]`;
const shapes = (sets) => sets.map((s) => s.rules.map(({ centre, width, weight }) => ({ centre, width, weight })));
const circle = (name, radius) => ({
  name, trajectory: { kind: "circle", centre: [0, 0, 0.4], radius, period: 4 }, controller: { kind: "dgfnc" },
});

/** Clears the section's result line, runs `action`, and returns the line's text once it has one. */
async function result(action) {
  const line = '[data-result="library"]';
  await page.evaluate((sel) => (document.querySelector(sel).textContent = ""), line);
  await action();
  await page.waitForFunction((sel) => document.querySelector(sel).textContent.length > 0, line);
  return page.textContent(line);
}
/** Types `name` into the section's name field. */
const typeName = (name) => page.fill('[data-library="name"]', name);
/** Chooses a JSON file for the upload input. */
const upload = (name, body) => page.setInputFiles('[data-library="upload"]',
  { name, mimeType: "application/json", buffer: Buffer.from(JSON.stringify(body)) });

test("save this run, its rules and the session under a typed name; they are listed", async () => {
  await typeName("browser run");
  assert.equal(await result(() => page.click('[data-action="save-run"]')), "saved run 'browser run'");
  await page.waitForSelector(entry("runs", "browser run"));
  await typeName("browser rules");
  assert.equal(await result(() => page.click('[data-action="library-save-rules"]')), "saved rule set 'browser rules'");
  await page.waitForSelector(entry("rules", "browser rules"));
  await typeName("browser state");
  assert.equal(await result(() => page.click('[data-action="save-session"]')), "saved session 'browser state'");
  await page.waitForSelector(entry("sessions", "browser state"));
  const all = await library();
  assert.deepEqual([all.runs, all.rules, all.sessions].map((l) => l.map((e) => e.name)),
    [["browser run"], ["browser rules"], ["browser state"]]);
  assert.match(all.runs[0].source, /^session main at step \d+$/);
});

test("an uploaded scenario is checked by the server: a bad one shows its error naming the field", async () => {
  await typeName("");
  const text = await result(() => upload("too-wide.json", circle("too wide", 0.5)));
  assert.match(text, /^400 invalid_field: .*\(field: scenario\.trajectory\.radius\)$/);
  assert.equal((await library()).runs.length, 1, "nothing saved");
  assert.equal(await result(() => upload("replay-me.json", circle("replayed", 0.02))),
    "uploaded replay-me.json as run 'replay-me'");
  await page.waitForSelector(entry("runs", "replay-me"));
  const rules = await api(server, "GET", "/api/v1/controller/snapshot");
  assert.equal(await result(() => upload("uploaded.rules.json", rules.json)),
    "uploaded uploaded.rules.json as rule set 'uploaded.rules'");
  await page.waitForSelector(entry("rules", "uploaded.rules"));
});

test("rename and download an entry", async () => {
  await typeName("renamed run");
  assert.equal(await result(() => page.click(`${entry("runs", "browser run")} [data-action="rename"]`)),
    "renamed 'browser run' to 'renamed run'");
  await page.waitForSelector(entry("runs", "renamed run"));
  assert.ok((await library()).runs.some((e) => e.name === "renamed run"));
  const [file] = await Promise.all([page.waitForEvent("download"),
    page.click(`${entry("runs", "renamed run")} [data-action="download"]`)]);
  assert.equal(file.suggestedFilename(), "renamed-run.scenario.json");
  const scenario = JSON.parse(readFileSync(await file.path(), "utf8"));
  assert.equal(scenario.trajectory.kind, "circle");
  await typeName("");
  const empty = await result(() => page.click(`${entry("runs", "replay-me")} [data-action="rename"]`));
  assert.match(empty, /^400 invalid_field: .*\(field: name\)$/, "an empty name is refused, verbatim");
});

test("warm-start from a rule set, replay a run, fork a saved session", async () => {
  assert.equal((await api(server, "POST", "/api/v1/sim/pause")).status, 200);
  const id = Number((await page.getAttribute(entry("rules", "browser rules"), "data-entry")).split("/")[1]);
  const saved = (await api(server, "GET", `/api/v1/library/rules/${id}`)).json.rules;
  assert.notDeepEqual(shapes((await api(server, "GET", "/api/v1/controller/rules")).json), shapes(saved));
  assert.match(await result(() => page.click(`${entry("rules", "browser rules")} [data-action="load"]`)),
    /^warm start from 'browser rules' at step \d+$/);
  assert.deepEqual(shapes((await api(server, "GET", "/api/v1/controller/rules")).json), shapes(saved));

  assert.match(await result(() => page.click(`${entry("runs", "replay-me")} [data-action="load"]`)),
    /^replaying 'replay-me' from t = 0$/);
  assert.equal((await api(server, "GET", "/api/v1/config")).json.scenario.name, "replayed");

  await typeName("forked in the browser");
  assert.match(await result(() => page.click(`${entry("sessions", "browser state")} [data-action="load"]`)),
    /^forked 'browser state' into session [0-9a-f]{8} open it$/);
  const forked = await page.getAttribute("[data-forked]", "data-forked");
  const listed = (await api(server, "GET", "/api/v1/sessions")).json.sessions;
  assert.ok(listed.some((s) => s.id === forked && s.name === "forked in the browser"), JSON.stringify(listed));
  assert.match(await page.getAttribute("[data-forked]", "href"), new RegExp(`^/\\?session=${forked}&token=`));
  assert.equal((await api(server, "POST", "/api/v1/sim/resume")).status, 200);
});

test("a student's page loads into its own session; saving is refused, the panel says why", async () => {
  const made = await api(server, "POST", "/api/v1/sessions", { name: "Ada" });
  assert.equal(made.status, 201, made.text);
  const { id, url, token } = made.json;
  const pause = await api(server, "POST", `/api/v1/sessions/${id}/sim/pause`, undefined, { token });
  assert.equal(pause.status, 200, "paused: its rules hold still once loaded");
  const mine = await openPage(session.browser.context, `${server.origin}${url}`);
  try {
    await until(mine, async () => (await snapshot(mine)).writable && (await mine.$(entry("rules", "browser rules"))),
      "the student's panel with the library");
    const rulesId = (await mine.getAttribute(entry("rules", "browser rules"), "data-entry")).split("/")[1];
    const saved = (await api(server, "GET", `/api/v1/library/rules/${rulesId}`)).json.rules;
    await mine.click(`${entry("rules", "browser rules")} [data-action="load"]`);
    await until(mine, async () => /^warm start from/.test(await mine.textContent('[data-result="library"]')),
      "the warm start's result line");
    const rules = (await api(server, "GET", `/api/v1/sessions/${id}/controller/rules`)).json;
    assert.deepEqual(shapes(rules), shapes(saved), "the student's own session has the rules");

    await mine.fill('[data-library="name"]', "mine");
    await mine.click('[data-action="save-run"]');
    await until(mine, async () => (await mine.textContent('[data-result="library"]')).startsWith("403"),
      "the refusal on the result line");
    assert.match(await mine.textContent('[data-result="library"]'),
      new RegExp(`^403 forbidden: .*student session '${id}': changing the library needs the teacher's`));
    assert.ok(!(await library()).runs.some((e) => e.name === "mine"));
    assert.deepEqual(unexpectedProblems(mine), []);
  } finally {
    await mine.close();
  }
});

test("delete an entry", async () => {
  assert.equal(await result(() => page.click(`${entry("runs", "replay-me")} [data-action="delete"]`)),
    "deleted 'replay-me'");
  await page.waitForSelector(entry("runs", "replay-me"), { state: "detached" });
  assert.deepEqual((await library()).runs.map((e) => e.name), ["renamed run"]);
  await screenshot(page, "library");
});
