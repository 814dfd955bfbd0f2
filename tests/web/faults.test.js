// When a robot is lost, the page says so: a banner names the robot (main or which ghost, its
// controller), why and when, for a page that joins later too, and its Reset starts over; a
// ghost's fault leaves the main robot running; --auto-reset clears it by itself. The rules readout
// marks a joint whose controller reached r_max.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api } from "../api/lib/server.js";
import {
  startDashboard, startRunningDashboard, openPage, screenshot, snapshot, until, unexpectedProblems,
} from "./lib/browser.js";

let session, server, page;
before(async () => {
  session = await startRunningDashboard(["--rate-limit", "0", "--loop-timing", "modelled"]);
  ({ server, page } = session);
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

const bannerShown = (p) => p.evaluate(() => !document.getElementById("fault-banner").hidden);
const faultLine = (p, robot) =>
  p.evaluate((r) => document.querySelector(`#fault-banner [data-robot="${r}"]`)?.textContent ?? null, robot);

test("a main-robot fault shows who, why and when; a page that joins later sees it; its Reset starts over", async () => {
  assert.equal(await bannerShown(page), false, "no banner while every robot runs");
  // motor 1 gives no torque: the platform tilts over
  assert.equal((await api(server, "POST", "/api/v1/actions", { fault: [0, 1, 1] })).status, 200);
  const line = await until(page, async () => faultLine(page, 0), "the fault banner");
  const fault = (await api(server, "GET", "/api/v1/config")).json.robots[0].fault;
  assert.ok(fault, "the server has the fault");
  assert.equal(line,
    `main robot (DGFNC) stopped at t = ${fault.time.toFixed(3)} s: ${fault.text} — every robot waits for a reset.`);
  assert.match(fault.text, /tilt limit/);
  await screenshot(page, "fault-main");

  const late = await openPage(session.browser.context, server.url);
  try {
    assert.equal(await until(late, async () => faultLine(late, 0), "the banner on a page that joined after the fault"),
      line);
    await until(late, async () => (await snapshot(late)).writable, "write access on the late page");
    await late.click('#fault-banner [data-action="fault-reset"]');
    await until(late, async () => !(await bannerShown(late)), "the banner gone after the reset");
    await until(page, async () => !(await bannerShown(page)), "the banner gone on the first page too");
    assert.equal((await api(server, "GET", "/api/v1/state")).json.faulted, false);
    const again = await until(page, async () => {
      const s = await snapshot(page);
      return s.time !== null && s.time < fault.time && s.time > 0.2 ? s : null;
    }, "sim time running again from 0");
    assert.deepEqual(again.faults, []);
    assert.deepEqual(unexpectedProblems(late), []);
  } finally {
    await late.close();
  }
});

test("a ghost's fault names the ghost and its controller; the main robot runs on", async () => {
  const r = await api(server, "POST", "/api/v1/ghosts", { controller: { kind: "pid", params: { ki: 10000 } } });
  assert.equal(r.status, 200, r.text);
  const ghost = r.json.robot;
  const line = await until(page, async () => faultLine(page, ghost), "the ghost's fault banner");
  const stopped = `^ghost ${ghost} \\(PID\\) stopped at t = \\d+\\.\\d{3} s: .*tilt limit.*`;
  assert.match(line, new RegExp(`${stopped} — the main robot and the other ghosts run on\\.$`));
  assert.equal(await faultLine(page, 0), null);
  const t1 = (await snapshot(page)).time;
  await page.waitForTimeout(1000);
  assert.ok((await snapshot(page)).time > t1 + 0.3, "the main robot's time goes on");
  await screenshot(page, "fault-ghost");
  await page.click(`[data-ghost="${ghost}"] [data-action="remove-ghost"]`);
  await until(page, async () => !(await bannerShown(page)), "the banner gone with the ghost");
});

test("--auto-reset: the banner says the session resets by itself, and goes when it has", async () => {
  const auto = await startDashboard(["--rate-limit", "0", "--loop-timing", "modelled", "--auto-reset", "1.5"]);
  try {
    await until(auto.page, async () => (await snapshot(auto.page)).time > 0.3, "a running page");
    assert.equal((await api(auto.server, "POST", "/api/v1/actions", { fault: [0, 1, 1] })).status, 200);
    await until(auto.page, async () => faultLine(auto.page, 0), "the fault banner");
    assert.match(await auto.page.textContent("#fault-banner"), /resets by itself 1\.5 s after the fault/);
    await until(auto.page, async () => !(await bannerShown(auto.page)), "the banner gone after the auto reset");
    const logged = async () => /the server: auto reset after fault/.test(await auto.page.textContent("#panel-log"));
    await until(auto.page, logged, "the log line");
  } finally {
    const { problems, code } = await auto.stop();
    assert.equal(code, 0);
    assert.deepEqual(problems, []);
  }
});

test("a joint at its controller's r_max is marked 'R_max reached' in the rules readout", async () => {
  const paused = await startDashboard(["--rate-limit", "0", "--loop-timing", "modelled", "--paused"]);
  try {
    const p = paused.page;
    await until(p, async () => (await snapshot(p)).writable, "the panel");
    // From rest the circle needs one rule per joint: with r_max = 1 every joint is full at once.
    assert.equal((await api(paused.server, "PATCH", "/api/v1/controller", { params: { r_max: 1 } })).status, 200);
    assert.equal((await api(paused.server, "POST", "/api/v1/sim/resume")).status, 200);
    const marks = await until(p, async () => {
      const n = await p.$$eval("#st-rules .rmax", (els) => els.map((e) => [e.textContent, e.title]));
      return n.length === 3 ? n : null;
    }, "three joints marked");
    for (const [text, title] of marks) {
      assert.equal(text, "1 R_max reached");
      assert.match(title, /R = R_max = 1 rules\. Its controller adds no more rules/);
    }
    await screenshot(p, "rules-rmax");
    // raised again in the panel: the marks go
    await p.fill('[data-param="r_max"]', "25");
    await p.press('[data-param="r_max"]', "Enter");
    const unmarked = async () => (await p.$$("#st-rules .rmax")).length === 0
      && /^\d+\/\d+\/\d+$/.test(await p.textContent("#st-rules"));
    await until(p, unmarked, "no mark below r_max");
  } finally {
    const { problems, code } = await paused.stop();
    assert.equal(code, 0);
    assert.deepEqual(problems, []);
  }
});
