// The dashboard against a real `psplab serve`: the page loads with no console errors, the 3D
// canvas shows the robot where the platform is, state frames arrive and the plots grow, the
// camera presets and the error magnifier work, the CSV and PNG exports download.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { api, connect } from "../api/lib/server.js";
import { startDashboard, screenshot, snapshot, until, paintedPixels } from "./lib/browser.js";

let session, server, page;
before(async () => {
  session = await startDashboard();
  ({ server, page } = session);
});
after(async () => {
  session.server = server;
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

test("the page goes live and the canvas shows the robot where the platform is", async () => {
  await until(page, async () => (await snapshot(page)).connection === "live", "a live connection");
  await until(page, async () => (await snapshot(page)).frames > 5, "rendered frames");
  const at = await page.evaluate(() => window.psplab.platformOnCanvas());
  const platform = await paintedPixels(page, at, 20);
  assert.ok(
    platform.painted > 0.1 * platform.total, `platform area: ${platform.painted} of ${platform.total} pixels painted`);
  const height = await page.evaluate(() => document.getElementById("scene").getBoundingClientRect().height);
  const corner = await paintedPixels(page, [12, height - 12], 10);  // bottom-left corner of the view: background
  assert.ok(corner.painted < 0.05 * corner.total, `corner: ${corner.painted} of ${corner.total} painted`);
  await screenshot(page, "dashboard-live");
});

test("frames arrive and the error plot grows; the status bar follows the simulation", async () => {
  // the error plot's newest time: it moves on (its count of points stops growing once the window is full)
  const newest = () => page.evaluate(() => window.psplab.plots.charts[0].plot.data[0].at(-1));
  const a = await snapshot(page), aEnd = await newest();
  await page.waitForTimeout(2000);
  const b = await snapshot(page), bEnd = await newest();
  assert.ok(b.points > 10 && bEnd > aEnd, `error plot: ${b.points} points, newest t ${aEnd} → ${bEnd} s`);
  assert.ok(b.time > a.time, `sim time ${a.time} → ${b.time}`);
  const state = (await api(server, "GET", "/api/v1/state")).json;
  assert.ok(Math.abs(state.time - b.time) < 5, `page time ${b.time} s vs server ${state.time} s`);
  const error = Number(await page.textContent("#st-error"));
  assert.ok(Number.isFinite(error) && error >= 0, `status error ${error}`);
  assert.match(await page.textContent("#st-rules"), /^\d+\/\d+\/\d+$/);
  const series = await page.evaluate(() => window.psplab.plots.charts.map((c) => [c.spec.id, c.plot.data[1].length]));
  for (const [id, n] of series) assert.ok(n > 10, `${id} chart has ${n} points`);
});

test("camera presets and the ×1000 error magnifier", async () => {
  for (const preset of ["top", "side", "iso"]) {
    await page.click(`[data-camera="${preset}"]`);
    await page.waitForTimeout(300);
    const at = await page.evaluate(() => window.psplab.platformOnCanvas());
    const p = await paintedPixels(page, at, 12);
    assert.ok(p.painted > 0, `${preset}: the platform is drawn`);
    await screenshot(page, `camera-${preset}`);
  }
  await page.selectOption("#exaggeration", "1000");
  assert.match(await page.textContent("#exaggeration-label"), /MAGNIFIED ×1000/);
  assert.equal(await page.isVisible("#exaggeration-label"), true);
  await page.waitForTimeout(500);
  await screenshot(page, "error-x1000");
  await page.selectOption("#exaggeration", "1");
  assert.equal(await page.isVisible("#exaggeration-label"), false);
});

test("exports: recent samples as CSV with the hello's names (GET /history's columns), the plots as PNG", async () => {
  const c = await connect(server);
  const fields = c.hello.sample_fields;
  await c.close();
  const [csv] = await Promise.all([page.waitForEvent("download"), page.click("#export-csv")]);
  const text = readFileSync(await csv.path(), "utf8").trim().split("\n");
  assert.equal(text[0], fields.join(","), "the hello's sample_fields, comma-joined");
  const history = (await api(server, "GET", "/api/v1/history?since=0&limit=1&format=csv")).text.split("\n")[0];
  assert.equal(text[0], history, "the header of GET /history?format=csv");
  assert.ok(text.length > 100, `${text.length} CSV lines`);
  const robot = fields.indexOf("robot");
  for (const line of text.slice(1)) {
    const cells = line.split(",");
    assert.equal(cells.length, fields.length, line);
    assert.equal(cells[robot], "0", "the main robot's rows (no ghost)");
  }
  const [png] = await Promise.all([page.waitForEvent("download"), page.click("#export-png")]);
  const bytes = readFileSync(await png.path());
  assert.deepEqual([...bytes.subarray(1, 4)], [0x50, 0x4e, 0x47], "a PNG file");
  assert.ok(bytes.length > 5000, `${bytes.length} bytes`);
});

test("the help explains what is shown and links the paper's section", async () => {
  await page.click("#help summary");
  const text = await page.textContent("#help");
  assert.match(text, /DGFNC/);
  assert.match(text, /At the default gains the learning you see/, "it says what learning does at the defaults");
  assert.match(await page.getAttribute("#paper-link", "href"), /^https:/);
  await screenshot(page, "help");
  await page.click("#help summary");
});
