// The Demos menu against a real `psplab serve`: one click per shipped demo resets the live
// session into it — sim time restarts, the trajectory and controller are the scenario's, its
// description shows while it plays — and its story is visible: the paper's rule growth, the push's
// disturbance, the payload change, the warm start's rules at t = 0, the PID ghost, the helix's fault.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { api, repo } from "../api/lib/server.js";
import { startDashboard, screenshot, snapshot, until } from "./lib/browser.js";

let session, server, page;
before(async () => {
  // Modelled loop timing: each demo plays the same on a loaded machine.
  session = await startDashboard(["--rate-limit", "0", "--loop-timing", "modelled"]);
  ({ server, page } = session);
  await until(page, async () => (await snapshot(page)).writable && (await page.$$("[data-demo]")).length > 0,
    "the Demos menu");
  await until(page, async () => (await snapshot(page)).time > 1, "a second of the default session");
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

const file = (name) => JSON.parse(readFileSync(join(repo, "assets/scenarios", `${name}.json`), "utf8"));
const get = async (path) => (await api(server, "GET", `/api/v1${path}`)).json;
const count = (list, cls) => list.filter((c) => c === cls).length;

/** Sim time of the oldest main-robot row the page keeps [s], null while it has none. */
const firstTime = () => page.evaluate(() => {
  const { app } = window.psplab;
  const s = app.store?.robots.get(0);
  return s && s.length ? s.value(0, app.layout.time) : null;
});

/** Waits until the page's newest main-robot row passed `t` [s]. */
const reach = (t, what) => until(page, async () => ((await snapshot(page)).time ?? 0) > t, what ?? `t > ${t} s`);

/**
 * Clicks the demo `name` in the menu and checks the session was reset into it: the reply, the
 * page's time from 0, the demo's description on the page, the scenario's trajectory and controller.
 */
async function play(name) {
  const scenario = file(name);
  await page.evaluate(() => (document.querySelector('[data-result="demo"]').textContent = ""));
  await page.click(`[data-demo="${name}"]`);
  await page.waitForFunction(() => document.querySelector('[data-result="demo"]').textContent.length > 0);
  const title = scenario.title.replace(/[()]/g, "\\$&");
  assert.match(await page.textContent('[data-result="demo"]'), new RegExp(`^loaded ${title}: t = 0$`));
  // The page starts over at the scenario_loaded event: from then on its rows are the new run's, from t = 0.
  const restarted = await until(page, async () => {
    const s = await snapshot(page);
    return s.scenario === name && (await firstTime()) !== null && (await firstTime()) < 0.3 ? s : null;
  }, `${name}: the page's time restarted`);
  assert.equal(await page.textContent("#demo-banner .demo-title"), scenario.title);
  assert.equal(await page.textContent("#demo-banner .demo-description"), scenario.description);
  assert.deepEqual(await get("/trajectory"), scenario.trajectory);
  assert.equal((await get("/controller")).kind, scenario.controller.kind);
  assert.equal((await get("/config")).scenario.name, name);
  return { scenario, restarted };
}

test("the menu lists every shipped demo", async () => {
  const names = await page.$$eval("[data-demo]", (els) => els.map((e) => [e.dataset.demo, e.textContent]));
  const listed = (await get("/demos")).demos.map((d) => [d.name, d.title]);
  assert.deepEqual(names, listed);
  assert.ok(listed.length >= 7, `${listed.length} demos`);
});

test("the paper's start: from no rules, the rules grow fast (its Fig. 3)", async () => {
  await play("paper-circle");
  assert.equal((await get("/trajectory")).ramp_in, 0, "the reference speed jumps at t = 0");
  const rules = await until(page, async () => {
    const r = (await page.textContent("#st-rules")).match(/\d+/g)?.map(Number) ?? [];
    return r.length === 3 && r.reduce((a, b) => a + b, 0) > 10 ? r : null;
  }, "rules growing past 10 in all");
  assert.ok(Math.max(...rules) > 5, `rules per joint ${rules}`);
  await screenshot(page, "demo-paper-circle");
});

test("the push: its disturbance at t = 3 s, marked in the plots and in 3D", async () => {
  await play("push");
  const before = count((await snapshot(page)).events, "disturbance");
  await reach(3.2);
  await until(page, async () => count((await snapshot(page)).events, "disturbance") > before, "a disturbance marker");
  assert.ok(await page.evaluate(() => window.psplab.view.markers.items.length > 0), "a marker in 3D");
  const events = (await get("/events?since=0&limit=10000")).events;
  const loaded = events.findLast((e) => e.kind === "scenario_loaded");
  const started = events.filter((e) => e.kind === "disturbance_started" && e.seq > loaded.seq);
  assert.ok(started.some((e) => e.step === 3000), "it started at t = 3 s");
  assert.match(await page.textContent("#panel-log"), /the scenario's timeline: disturbance tool_force impulse/);
  await screenshot(page, "demo-push");
});

test("the payload step: the payload changes at t = 4 s and the error stays small", async () => {
  await play("payload-step");
  await reach(4.3);
  const flagged = await page.evaluate(() => {
    const { app } = window.psplab;
    const s = app.store.robots.get(0), L = app.layout;
    const rows = [];
    for (let i = 0; i < s.length; i++) rows.push([s.value(i, L.time), s.value(i, L.disturbances), s.value(i, L.error)]);
    return rows;
  });
  assert.ok(flagged.every(([t, d]) => (t < 3.999) === !(d & 8)), "the payload flag from t = 4 s on, not before");
  assert.ok(flagged.some(([t]) => t > 4.1), "rows after the step");
  assert.ok(Math.max(...flagged.filter(([t]) => t > 4).map(([, , e]) => e)) < 1e-4, "DGFNC adapts: under 0.1 mm");
  assert.match(await page.textContent("#panel-log"), /the scenario's timeline: payload 1\.5 kg/);
});

for (const name of ["circle-warmstart", "paper-warmstart"]) {
  test(`${name}: the rules learned beforehand are loaded at t = 0`, async () => {
    const { scenario } = await play(name);
    assert.equal(scenario.warm_start.learn_for, 4);
    const first = (await get("/history?since=0&limit=1&fields=rules_1,rules_2,rules_3")).samples[0];
    assert.equal(first.step, 0);
    const rules = [first.rules_1, first.rules_2, first.rules_3];
    assert.ok(rules.every((r) => r >= 1), `rules at step 0: ${rules}`);
    const shown = (await page.textContent("#st-rules")).match(/\d+/g).map(Number);
    assert.ok(shown.every((r) => r >= 1), `the readout: ${shown}`);
  });
}

test("DGFNC vs a PID ghost: the ghost runs beside it, in the 3D view, the legend and the plots", async () => {
  await play("dgfnc-vs-pid");
  const ghosts = (await get("/ghosts")).ghosts;
  assert.equal(ghosts.length, 1);
  assert.equal(ghosts[0].controller.kind, "pid");
  const id = ghosts[0].robot;
  await until(page, async () => (await snapshot(page)).figures.includes(id), "the ghost's figure");
  assert.match(await page.textContent("#legend"), new RegExp(`ghost ${id} PID`));
  await until(page, async () => (await snapshot(page)).robots.includes(id), "the ghost's rows");
  const labels = await page.evaluate(() => window.psplab.plots.charts[0].spec.series.map((s) => s.label));
  assert.deepEqual(labels, ["DGFNC error", `ghost ${id} PID error`]);
  await screenshot(page, "demo-ghost");
});

test("the paper's helix: the robot is lost, and the banner says so; the next demo clears it", async () => {
  await play("paper-helix");
  const mainFault = () => document.querySelector('#fault-banner [data-robot="0"]')?.textContent;
  const line = await until(page, async () => page.evaluate(mainFault), "the fault banner");
  assert.match(line, /^main robot \(DGFNC\) stopped at t = \d+\.\d{3} s: .*limit.* — every robot waits for a reset\.$/);
  await screenshot(page, "demo-paper-helix");
  await play("push");
  assert.deepEqual((await snapshot(page)).faults, []);
  assert.equal(await page.evaluate(() => document.getElementById("fault-banner").hidden), true);
});
