// After the server restarts (same port, new session), the page reconnects by itself with
// back-off, notices the new session and shows its robot moving again.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer } from "../api/lib/server.js";
import { startDashboard, screenshot, snapshot, until } from "./lib/browser.js";

let session, server, page;
before(async () => {
  session = await startDashboard();
  ({ server, page } = session);
});
after(async () => {
  session.server = server;
  const { problems, code } = await session.stop({ restarting: true });
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors but the refused reconnects");
});

test("the page reconnects by itself after the server restarts", async () => {
  await until(
    page, async () => (await snapshot(page)).connection === "live" && (await snapshot(page)).time > 0.5, "live");
  const first = await snapshot(page);
  const port = server.port;
  assert.equal(await server.stop(), 0);
  server = null;
  await until(page, async () => (await snapshot(page)).connection === "reconnecting", "the page noticing the drop");
  assert.match(await page.getAttribute("#st-connection", "title"), /retry in [\d.]+ s \(attempt \d+\)/);
  await screenshot(page, "reconnecting");
  await page.waitForTimeout(1500);  // a refused attempt or two: the back-off grows
  server = await startServer(["--port", String(port)]);
  const back = await until(page, async () => {
    const s = await snapshot(page);
    return s.connection === "live" && s.session !== first.session && s.time > 0.3 ? s : null;
  }, "the new session live");
  assert.equal(back.figures.length, 1);
  const later = await until(page, async () => {
    const s = await snapshot(page);
    return s.time > back.time ? s : null;
  }, "time running in the new session");
  assert.ok(later.points > 0);
  await screenshot(page, "reconnected");
});
