// The control panel against a real `psplab serve`: a gain typed in the panel reaches the server
// and marks the plots; a bad value shows the server's error verbatim; a push produces its event,
// a marker and an error spike; a PID ghost appears as a second robot; pause stops sim time.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api } from "../api/lib/server.js";
import { startDashboard, screenshot, snapshot, until, paintedPixels } from "./lib/browser.js";

let session, server, page;
before(async () => {
  // Modelled loop timing: the controller does not depend on how loaded the machine is.
  session = await startDashboard(["--rate-limit", "0", "--loop-timing", "modelled"]);
  ({ server, page } = session);
  await until(page, async () => (await snapshot(page)).writable && (await page.$('[data-param="k1"]')), "the panel");
  await until(page, async () => (await snapshot(page)).time > 1, "a second of simulation");
});
after(async () => {
  session.server = server;
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

const count = (list, cls) => list.filter((c) => c === cls).length;

/** Types `value` into the parameter field `name` and presses Enter; returns its result line's text. */
async function typeParam(name, value) {
  const input = `[data-param="${name}"]`;
  const result = `.field:has(${input}) [data-result="${name}"]`;
  await page.evaluate((sel) => (document.querySelector(sel).textContent = ""), result);
  await page.fill(input, value);
  await page.press(input, "Enter");
  await page.waitForFunction((sel) => document.querySelector(sel).textContent.length > 0, result);
  return page.textContent(result);
}

test("a gain changed in the panel reaches the server and an event marker appears", async () => {
  const before = count((await snapshot(page)).events, "change");
  const text = await typeParam("k1", "45");
  assert.match(text, /^applied at step \d+ \(t = [\d.]+ s\)$/);
  const controller = (await api(server, "GET", "/api/v1/controller")).json;
  assert.deepEqual(controller.params.map((p) => p.k1), [45, 45, 45]);
  await until(page, async () => count((await snapshot(page)).events, "change") > before, "a change marker");
  // The marker is drawn: a blue vertical line (#1e6fd9) in the error chart.
  const bluePixels = () => page.evaluate(() => {
    const c = document.querySelector('[data-chart="error"] canvas');
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let n = 0;
    for (let i = 0; i < d.length; i += 4)
      if (Math.abs(d[i] - 0x1e) + Math.abs(d[i + 1] - 0x6f) + Math.abs(d[i + 2] - 0xd9) < 60) n++;
    return n;
  });
  await until(page, async () => (await bluePixels()) > 60, "a blue marker line in the error chart");
});

test("a bad value typed into a field shows the server's error verbatim", async () => {
  const text = await typeParam("k1", "-3");
  const direct = await api(server, "PATCH", "/api/v1/controller", { params: { k1: -3 } });
  assert.equal(direct.status, 400);
  const e = direct.json.error;
  assert.equal(text, `400 ${e.code}: ${e.message} (field: ${e.field})`);
  const word = await typeParam("k2", "fast");
  assert.match(word, /^400 .*number/);
  await screenshot(page, "panel-bad-value");
  assert.equal(
    (await api(server, "GET", "/api/v1/controller")).json.params[0].k1, 45, "the refused value changed nothing");
  assert.match(await typeParam("k1", "40"), /^applied at step/);  // back to the default for the push
});

test("a push produces its event, a marker and a visible error spike", async () => {
  const before = count((await snapshot(page)).events, "disturbance");
  assert.equal(await page.inputValue('[name="push_channel"]'), "tool_force");
  await page.fill('[name="push_force"]', "60");  // well above what the defaults shrug off at any phase
  await page.click('[data-action="push"]');
  await until(page, async () => count((await snapshot(page)).events, "disturbance") > before, "a disturbance marker");
  await page.waitForFunction(() => document.querySelector('[data-result="disturbance"]').textContent.length > 0);
  const reply = await page.textContent('[data-result="disturbance"]');
  assert.match(reply, /^applied at step \d+/);
  const pushStep = Number(reply.match(/step (\d+)/)[1]);
  const events = (await api(server, "GET", "/api/v1/events?since=0")).json.events;
  assert.ok(
    events.some((e) => e.kind === "disturbance_started" && e.step >= pushStep), "the server reports the disturbance");
  await page.waitForTimeout(1500);
  const errors = await page.evaluate((step) => {
    const { app } = window.psplab;
    const s = app.store.robots.get(0), L = app.layout;
    let before = 0, after = 0;
    for (let i = 0; i < s.length; i++) {
      const e = s.value(i, L.error), k = s.value(i, L.step);
      if (k < step && k >= step - 1000) before = Math.max(before, e);
      if (k >= step && k < step + 1000) after = Math.max(after, e);
    }
    return { before, after };
  }, pushStep);
  assert.ok(
    errors.after > 3 * errors.before && errors.after > 2e-5,
    `peak error ${errors.after} m after the push, ${errors.before} m before`);
  assert.equal(await page.evaluate(() => window.psplab.view.markers.items.length > 0), true, "a marker in 3D");
  await screenshot(page, "push");
});

test("a PID ghost added shows a second robot, translucent, in the plots too", async () => {
  await page.selectOption('[name="ghost_kind"]', "pid");
  await page.click('[data-action="add-ghost"]');
  await until(page, async () => (await snapshot(page)).figures.includes(1), "the ghost's figure");
  await page.waitForTimeout(800);
  assert.equal((await api(server, "GET", "/api/v1/ghosts")).json.ghosts.length, 1);
  const at = await page.evaluate(
    () => window.psplab.view.project(window.psplab.view.figures.get(1).platform.position.toArray()));
  assert.ok((await paintedPixels(page, at, 15)).painted > 0, "the ghost is drawn");
  assert.match(await page.textContent("#legend"), /ghost 1 PID/);
  const labels = await page.evaluate(() => window.psplab.plots.charts[0].spec.series.map((s) => s.label));
  assert.deepEqual(labels, ["DGFNC error", "ghost 1 PID error"]);
  await screenshot(page, "ghost");
  await page.click('[data-ghost="1"] [data-action="remove-ghost"]');
  await until(page, async () => (await snapshot(page)).figures.join() === "0", "the ghost gone from the 3D view");
  assert.equal((await api(server, "GET", "/api/v1/ghosts")).json.ghosts.length, 0);
  await until(page, async () => !/ghost/.test(await page.textContent("#legend")), "the ghost gone from the legend");
  await page.waitForTimeout(500);
  assert.equal((await snapshot(page)).figures.join(), "0", "no stale ghost from a frame in flight");
  await page.click('[data-action="add-ghost"]');  // a PID ghost again, for the rest of the session
  await until(page, async () => (await snapshot(page)).figures.length === 2, "a ghost again");
});

test("pause stops sim time; step advances it; resume runs again", async () => {
  await page.click('[data-action="pause"]');
  await until(page, async () => (await snapshot(page)).paused, "paused");
  const t1 = (await snapshot(page)).time;
  await page.waitForTimeout(1500);
  const t2 = (await snapshot(page)).time;
  assert.equal(t2, t1, "sim time stands still while paused");
  assert.match(await page.textContent("#st-rtf"), /paused/);
  await page.fill('[name="steps"]', "100");
  await page.click('[data-action="step"]');
  await until(page, async () => (await snapshot(page)).time > t1, "a step");
  const t3 = (await snapshot(page)).time;
  assert.ok(Math.abs(t3 - t1 - 0.1) < 0.011, `100 steps moved ${t3 - t1} s`);
  await screenshot(page, "paused");
  await page.click('[data-action="resume"]');
  await until(page, async () => (await snapshot(page)).time > t3 + 0.5, "running again");
});

test(
  "plant changes (payload, noise, fault), rules saved and warm-started, session as scenario, a new trajectory",
  async () => {
    await page.fill('[name="payload"]', "0.8");  // a gentle change: the learned rules stay valid
    await page.click('[data-action="payload"]');
    await page.waitForFunction(
      () => /applied at step/.test(document.querySelector("[data-result=\"disturbance\"]").textContent));
    await page.click('[data-action="heal"]');
    await page.waitForFunction(
      () => /applied at step/.test(document.querySelector("[data-result=\"disturbance\"]").textContent));
    const [rules] = await Promise.all([page.waitForEvent("download"), page.click('[data-action="save-rules"]')]);
    assert.equal(rules.suggestedFilename(), "psplab-rules.json");
    await page.waitForFunction(() => !document.querySelector('[data-action="warm-start"]').disabled);
    await page.click('[data-action="warm-start"]');
    await page.waitForFunction(
      () => /warm start|applied at step/.test(document.querySelector("[data-result=\"rules\"]").textContent));
    assert.match(await page.textContent('[data-result="rules"]'), /^applied at step \d+/);
    const [scenario] = await Promise.all([page.waitForEvent("download"), page.click('[data-action="scenario"]')]);
    assert.equal(scenario.suggestedFilename(), "psplab-session.json");
    const timeline = (await api(server, "GET", "/api/v1/session/scenario"))
                       .json.timeline.map((t) => Object.keys(t).find((k) => k !== "time"));
    for (const key of ["controller", "disturbance", "payload", "noise", "fault", "rules"])
      assert.ok(timeline.includes(key), `${key} in ${timeline}`);
    await page.selectOption('[name="trajectory_kind"]', "figure_eight");
    await page.click('[data-action="trajectory"]');
    await page.waitForFunction(
      () => /applied at step/.test(document.querySelector("[data-result=\"trajectory\"]").textContent));
    assert.equal((await api(server, "GET", "/api/v1/trajectory")).json.kind, "figure_eight");
    await page.fill('.field:has([name="x_amplitude"]) input', "0.5");
    await page.click('[data-action="trajectory"]');
    await page.waitForFunction(() => /^400 /.test(document.querySelector('[data-result="trajectory"]').textContent));
    await screenshot(page, "figure-eight");
    // Back onto the circle (the documented robust start from rest) for the reset that follows.
    await page.selectOption('[name="trajectory_kind"]', "circle");
    await page.click('[data-action="trajectory"]');
    await page.waitForFunction(
      () => /applied at step/.test(document.querySelector("[data-result=\"trajectory\"]").textContent));
    assert.equal((await api(server, "GET", "/api/v1/trajectory")).json.kind, "circle");
  });

test("a change by another client shows in the panel's log; the page's own changes do not repeat there", async () => {
  const r = await api(server, "PATCH", "/api/v1/controller", { params: { D1: 0.012 } });
  assert.equal(r.status, 200);
  await page.waitForFunction(() => /another client: .*D1/.test(document.getElementById("panel-log").textContent));
  assert.match(await page.textContent("#panel-log"), new RegExp(`step ${r.json.step} .*another client: .*D1`));
  assert.equal(await page.inputValue('[data-param="D1"]'), "0.012", "the field follows the server");
  const others = await page.evaluate(
    () => [...document.querySelectorAll("#panel-log div")]
            .map((d) => d.textContent)
            .filter((t) => /another client/.test(t)));
  assert.equal(others.length, 1, `only the other client's change is logged as another client's: ${others.join(" | ")}`);
  assert.match((await api(server, "PATCH", "/api/v1/controller", { params: { D1: 0.08 } })).text, /"step"/);
});

test("a preset chosen in the panel sets every gain: the paper's controller, then the defaults again", async () => {
  const schema = (await api(server, "GET", "/api/v1/schema")).json;
  const presets = schema.presets.dgfnc.map((p) => p.name);
  assert.deepEqual(
    await page.$$eval("[name=\"controller_preset\"] option", (os) => os.map((o) => o.value)), [...presets, ""]);
  // the previous test's last change (D1 back to its default) reaches the panel as another client's event
  await until(
    page, async () => (await page.inputValue("[name=\"controller_preset\"]")) === "default",
    "'default': the gains are the defaults");
  const paper = schema.presets.dgfnc.find((p) => p.name === "paper").params;
  await page.selectOption('[name="controller_preset"]', "paper");
  await page.click('[data-action="controller_preset"]');
  await page.waitForFunction(
    () => /applied at step/.test(document.querySelector("[data-result=\"controller_preset\"]").textContent));
  const params = (await api(server, "GET", "/api/v1/controller")).json.params;
  for (const p of params) for (const [name, value] of Object.entries(paper)) assert.equal(p[name], value, name);
  assert.equal(paper.D1, 0.01);
  assert.equal(paper.xi_max, 0);
  await until(
    page, async () => (await page.inputValue("[data-param=\"D1\"]")) === "0.01",
    "the D1 field showing the paper's value");
  await until(page, async () => (await page.inputValue('[name="controller_preset"]')) === "paper", "'paper' shown");
  assert.match(await typeParam("k1", "41"), /^applied at step/);
  await until(
    page, async () => (await page.inputValue("[name=\"controller_preset\"]")) === "", "'custom' once a gain differs");
  assert.equal(await page.textContent('[name="controller_preset"] option:checked'), "custom");
  await page.selectOption('[name="controller_preset"]', "default");
  await page.click('[data-action="controller_preset"]');
  await until(page, async () => (await api(server, "GET", "/api/v1/controller")).json.params[0].D1 ===
    schema.controllers.dgfnc.find((s) => s.name === "D1").default, "the default D1 back on the server");
  await until(
    page, async () => (await page.inputValue("[name=\"controller_preset\"]")) === "default", "'default' shown again");
});

test("reset starts the run again from t = 0: plots and markers start over", async () => {
  // A fresh DGFNC first (no warm-start rules): the reset is then the documented cold start.
  await page.click('[data-action="controller"]');
  await page.waitForFunction(
    () => /applied at step/.test(document.querySelector("[data-result=\"controller\"]").textContent));
  const before = (await snapshot(page)).time;
  assert.ok(before > 3);
  await page.click('[data-action="reset"]');
  // The new session's samples and the reset event reach the page separately: wait for both.
  const after = await until(page, async () => {
    const s = await snapshot(page);
    return s.time !== null && s.time < 1.5 && s.events.filter((c) => c !== "rule").length <= 1 ? s : null;
  }, "the time back near 0 and the markers cleared");
  assert.ok(after.events.filter((c) => c !== "rule").length <= 1, `markers after the reset: ${after.events}`);
  assert.equal(await page.evaluate(() => window.psplab.view.markers.items.length), 0);
  await until(page, async () => (await snapshot(page)).time > 2, "running on after the reset").catch(async (e) => {
    throw new Error(`${e.message}; page ${JSON.stringify(await snapshot(page))}; server ${
      (await api(server, "GET", "/api/v1/state")).text.slice(0, 300)}`);
  });
  await screenshot(page, "after-reset");
});
