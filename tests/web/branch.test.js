// The timeline under the plots: dragged back, the 3D view and the plots show that moment from the
// server's history while the robot runs on live; "live" returns; "branch here" makes a session from
// the step shown, paused there with the state it had, and opens its dashboard in a second tab.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api, sleep, startServer } from "../api/lib/server.js";
import { launch, openPage, screenshot, snapshot, unexpectedProblems, until } from "./lib/browser.js";

const teacher = "teacher-token-timeline";
let server, browser, page;
before(async () => {
  server = await startServer(["--token", teacher, "--speed", "10"]);
  for (let k = 0; k < 240 && (await api(server, "GET", "/api/v1/sim")).json.step < 40_000; ++k) await sleep(500);
  assert.equal((await api(server, "PATCH", "/api/v1/sim", { speed: 1 }, { token: teacher })).status, 200);
  browser = await launch();
  page = await openPage(browser.context, `${server.origin}/?token=${teacher}`);
});
after(async () => {
  const problems = unexpectedProblems(page);
  await browser.close();
  assert.equal(await server.stop(), 0);
  assert.deepEqual(problems, [], "no console errors");
});

/** Drags the timeline to `step` (as a user's drag ends: an input event on the slider). */
const scrubTo = (step) => page.evaluate((s) => {
  const range = document.getElementById("tl-range");
  range.value = String(s);
  range.dispatchEvent(new Event("input"));
}, step);

test("dragged back, the view and plots show that moment while the robot runs on; live returns", async () => {
  const past = await until(page, async () => {
    const shown = await page.isVisible("#tl-range");
    const r = (await api(server, "GET", "/api/v1/sim")).json.past;
    return shown && r && r.last_step - r.first_step > 30_000 ? r : null;
  }, "a timeline over 30 s of the past");
  const slider = await page.$eval("#tl-range", (e) => ({ value: e.value, max: e.max }));
  assert.equal(slider.value, slider.max, "live: the slider rests on the newest step");
  const at = past.last_step - 20_000;  // 20 s back
  await scrubTo(at);
  const shown = await until(page, async () => {
    const s = await snapshot(page);
    return s.past?.step === at && s.past.rows > 0 ? s : null;
  }, "the moment drawn");
  assert.match(await page.textContent("#tl-label"), new RegExp(`step ${at}\\b.*s ago`));
  assert.equal(await page.getAttribute("#view", "data-mode"), "past");
  await until(page, async () => {  // the plots end at that moment, 20 s before the live end
    const x = await page.evaluate(() => Array.from(window.psplab.plots.charts[0].plot.data[0]));
    return x.length && Math.abs(x.at(-1) - at * 1e-3) < 0.02 && x.at(-1) - x[0] > 9 ? x : null;
  }, "plots ending at the moment shown");
  await sleep(1000);
  const later = await snapshot(page);
  assert.ok(later.time > shown.time + 0.5, `the stream runs on (t ${shown.time} → ${later.time} s)`);
  assert.equal(later.past.step, at, "and the view stays on the moment");
  await screenshot(page, "timeline-past");

  await page.click("#tl-live");
  await until(page, async () => (await snapshot(page)).past === null, "back to live");
  assert.equal(await page.textContent("#tl-label"), "live");
  assert.equal(await page.getAttribute("#view", "data-mode"), "live");
});

test("branch here opens a second dashboard on a session paused at that step", async () => {
  const { past } = (await api(server, "GET", "/api/v1/sim")).json;
  const at = past.last_step - 5_000;
  await scrubTo(at);
  await until(page, async () => (await snapshot(page)).past?.step === at, "the moment drawn");
  assert.equal(await page.isDisabled("#tl-branch"), false, "the teacher may branch");
  const [tab] = await Promise.all([browser.context.waitForEvent("page"), page.click("#tl-branch")]);
  await tab.waitForURL(/\?session=[0-9a-f]+/);
  const id = new URL(tab.url()).searchParams.get("session");
  await until(tab, () => !tab.url().includes("token="), "the token dropped from the address bar");
  const sim = (await api(server, "GET", `/api/v1/sessions/${id}/sim`)).json;
  assert.equal(sim.step, at, "the branch starts at the step shown");
  assert.equal(sim.paused, true);
  await until(tab, async () => /branch at t = \d+\.\d{3} s's robot/.test(await tab.textContent("#st-session")),
    "the branch's dashboard naming it");
  await until(tab, () => tab.evaluate(() => window.psplab.snapshot().paused), "the dashboard showing it paused");
  assert.match(await page.textContent("#panel-log"), new RegExp(`made at step ${at}, paused there`));
  await screenshot(tab, "timeline-branch");
  await tab.close();
});
