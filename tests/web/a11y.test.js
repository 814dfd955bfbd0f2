// WCAG 2.1 A/AA (axe-core's rules) on every page: the dashboard on a desktop and on a 390 px phone,
// the join page and the teacher's view, each with a fault banner and a class challenge's
// leaderboard showing — no violations.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { api, repo, startServer } from "../api/lib/server.js";
import { launch, openPage, screenshot, snapshot, until, unexpectedProblems } from "./lib/browser.js";
import { wcagViolations } from "./lib/axe.js";

const TEACHER = "a11y-teacher-token";
let server, desktop;
before(async () => {
  desktop = await launch();
  server = await startServer(["--token", TEACHER, "--rate-limit", "0", "--loop-timing", "modelled"]);
  await api(server, "POST", "/api/v1/sessions", { name: "Ada" }, { token: TEACHER });
  const challenge = JSON.parse(readFileSync(join(repo, "assets/challenges/helix-payload.json"), "utf8"));
  challenge.duration = 1;
  challenge.timeline = [];
  challenge.output.windows = [{ name: "all", from: 0, to: 1 }];
  const started = await api(server, "POST", "/api/v1/challenge", { scenario: challenge }, { token: TEACHER });
  assert.equal(started.status, 202, started.text);
  const ranked = async () => (await api(server, "GET", "/api/v1/challenge")).json.results.length === 2;
  for (let k = 0; k < 300 && !(await ranked()); ++k) await new Promise((r) => setTimeout(r, 100));
  // motor 1 gives no torque: the teacher's robot tilts over and stays faulted
  assert.equal((await api(server, "POST", "/api/v1/actions", { fault: [0, 1, 1] }, { token: TEACHER })).status, 200);
  for (let k = 0; k < 300 && !(await api(server, "GET", "/api/v1/config")).json.robots[0].fault; ++k)
    await new Promise((r) => setTimeout(r, 100));
});
after(async () => {
  await desktop.close();
  assert.equal(await server.stop(), 0);
});

/** The canvases of `page` without an accessible name (axe does not ask for one). */
const unnamedCanvases = (page) =>
  page.$$eval("canvas", (all) => all.filter((c) => !c.getAttribute("aria-label")?.trim()).map((c) => c.outerHTML));

/** The dashboard with its fault banner, leaderboard and data table, then axe over it. */
async function checkDashboard(browser, name) {
  const page = await openPage(browser.context, `${server.origin}/?token=${TEACHER}`);
  try {
    await until(page, async () => (await snapshot(page)).faults.includes(0), "the fault banner");
    await until(page, (p) => p.locator("#leaderboard-rows tr").count().then((n) => n === 2), "the leaderboard");
    await page.click("#leaderboard summary");
    await page.click("#data-view summary");
    await until(page, (p) => p.locator("#data-rows tr").count(), "the data table");
    await screenshot(page, `a11y-${name}`);
    assert.deepEqual(await wcagViolations(page), []);
    assert.ok((await page.locator("canvas").count()) >= 6, "the 3D view and the plots");
    assert.deepEqual(await unnamedCanvases(page), []);
    assert.deepEqual(unexpectedProblems(page), []);
  } finally {
    await page.close();
  }
}

test("the dashboard on a desktop: no WCAG 2.1 A/AA violation", () => checkDashboard(desktop, "dashboard"));

test("the dashboard on a 390 px phone: no WCAG 2.1 A/AA violation", async () => {
  const phone = await launch({ width: 390, height: 844, isMobile: true, hasTouch: true });
  try {
    await checkDashboard(phone, "dashboard-phone");
  } finally {
    await phone.close();
  }
});

test("the join page and the teacher's view: no WCAG 2.1 A/AA violation", async () => {
  const join = await openPage(desktop.context, `${server.origin}/join${new URL(await server.classLink()).search}`);
  assert.deepEqual(await wcagViolations(join), [], "join page");
  const teacher = await openPage(desktop.context, `${server.origin}/teacher?token=${TEACHER}`);
  await until(teacher, (p) => p.locator(".card[data-fault]").count().then((n) => n === 1), "the faulted card");
  await until(teacher, (p) => p.locator("#leaderboard-rows tr").count().then((n) => n === 2), "the leaderboard");
  await screenshot(teacher, "a11y-teacher");
  assert.deepEqual(await wcagViolations(teacher), [], "teacher's view");
  assert.deepEqual(await unnamedCanvases(teacher), []);
  assert.doesNotMatch(await teacher.textContent("#class-grid"), /\p{Extended_Pictographic}/u, "no emoji");
  assert.deepEqual(unexpectedProblems(join), []);
  assert.deepEqual(unexpectedProblems(teacher), []);
});
