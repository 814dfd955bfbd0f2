// A page that opens after the server has run for a while fills its plots from the server's
// history before it goes live: the plot's data start before the connection, and history and
// stream meet without a gap or a step twice; widening the plot window fetches what is missing.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api, sleep, startServer } from "../api/lib/server.js";
import { launch, openPage, screenshot, snapshot, unexpectedProblems, until } from "./lib/browser.js";

let server, browser, page;
before(async () => {
  server = await startServer(["--speed", "10"]);  // 70 s of simulated time in 7 s, then real time
  for (let k = 0; k < 240 && (await api(server, "GET", "/api/v1/sim")).json.step < 70_000; ++k) await sleep(500);
  assert.equal((await api(server, "PATCH", "/api/v1/sim", { speed: 1 })).status, 200);
  browser = await launch();
  page = await openPage(browser.context, server.url);
});
after(async () => {
  const problems = unexpectedProblems(page);
  await browser.close();
  assert.equal(await server.stop(), 0);
  assert.deepEqual(problems, [], "no console errors");
});

/** The main robot's rows in the page's store: steps and times, oldest first. */
const rows = () => page.evaluate(() => {
  const { app } = window.psplab;
  const r = app.store.robots.get(0);
  const steps = [], times = [];
  for (let i = 0; i < r.length; i++) {
    steps.push(r.value(i, app.layout.step));
    times.push(r.value(i, app.layout.time));
  }
  return { steps, times };
});

/** Asserts that `steps` go up by 10 (the stream's decimation) everywhere up to step `to`. */
function assertNoSeam(steps, to) {
  for (let i = 1; i < steps.length && steps[i] <= to; i++)
    assert.equal(steps[i] - steps[i - 1], 10, `steps ${steps[i - 1]} → ${steps[i]}`);
}

test("the plots start before the page connected, and history and stream meet without a seam", async () => {
  const s = await until(page, async () => {
    const x = await snapshot(page);
    return x.history.rows > 0 && x.history.liveFrom !== null ? x : null;
  }, "the history fill");
  const live = s.history.liveFrom;  // the first step the stream brought
  assert.ok(live > 60_000, `connected late (step ${live})`);
  const { steps } = await rows();
  assert.ok(steps[0] <= live - 9_900, `the rows start 10 s before the connection (${steps[0]}, live from ${live})`);
  assert.ok(steps.includes(live) && steps.includes(live - 10), "the last history row is one step before the stream's");
  assertNoSeam(steps, live);
  for (let i = 1; i < steps.length; i++) assert.ok(steps[i] > steps[i - 1], `no step twice (${steps[i]})`);
  await until(page, async () => (await snapshot(page)).points > 900, "the plot drawn from the filled rows");
  const x = await page.evaluate(() => Array.from(window.psplab.plots.charts[0].plot.data[0]));
  assert.ok(x[0] < live * 1e-3 - 1, `the error plot starts at t = ${x[0]} s, before the connection (${live * 1e-3} s)`);
  assert.ok(x[0] <= x.at(-1) - 9.98, `and fills its 10 s window: ${x[0]} … ${x.at(-1)} s`);
  for (let i = 1; i < x.length && x[i] <= live * 1e-3; i++)
    assert.ok(x[i] - x[i - 1] < 0.0101, `no gap in the plot at t = ${x[i]} s`);
  await screenshot(page, "history-filled");
});

test("widening the plot window fills the rest from the history", async () => {
  const before = (await rows()).steps;
  await page.selectOption("#window", "60");
  const after = await until(page, async () => {
    const r = await rows();
    return r.steps[0] < before[0] - 40_000 ? r : null;
  }, "60 s of rows");
  assert.ok(after.steps[0] <= after.steps.at(-1) - 59_000, `from ${after.steps[0]} to ${after.steps.at(-1)}`);
  assertNoSeam(after.steps, before[0] + 10);
  await until(page, async () => (await snapshot(page)).points > 5_000, "the 60 s plot");
  await screenshot(page, "history-60s");
});
