// The teacher's view on a projector (1920×1080): one socket for the class shows every session live,
// each card opens that session's dashboard, and the actions reach every session at once (push,
// lock the students' gains, remove, a challenge with its leaderboard).
import { test } from "node:test";
import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { api, metric, repo, scenarioFile, startServer } from "../api/lib/server.js";
import { launch, openPage, screenshot, until, unexpectedProblems } from "./lib/browser.js";

test("the class on a projector: live cards, one socket, actions on every session", async () => {
  const teacher = "projector-teacher-token";
  const server = await startServer(["--token", teacher]);
  const browser = await launch({ width: 1920, height: 1080 });
  try {
    const students = [];
    for (const name of ["Ada", "Grace", "Alan"])
      students.push((await api(server, "POST", "/api/v1/sessions", { name }, { token: teacher })).json);
    const page = await openPage(browser.context, `${server.origin}/teacher?token=${teacher}`);
    await until(page, (p) => p.locator(".card").count().then((n) => n === 4), "four cards");
    assert.deepEqual(await page.locator(".card .name").allTextContents(), ["teacher", "Ada", "Grace", "Alan"]);
    const t0 = Number((await page.textContent(`.card[data-id="${students[0].id}"] .time`)).split(" ")[0]);
    await until(page, async (p) => Number((await p.textContent(`.card[data-id="${students[0].id}"] .time`))
      .split(" ")[0]) > t0 + 0.5, "Ada's card running on");
    const boxes = await page.locator(".card").evaluateAll((cards) => cards.map((c) => c.getBoundingClientRect().top));
    assert.equal(new Set(boxes).size, 1, "the four cards in one row on a projector");
    assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), "no horizontal scroll");
    assert.equal(await page.getAttribute(`.card[data-id="${students[1].id}"] .open`, "href"),
      `/?session=${students[1].id}&token=${teacher}`);
    await screenshot(page, "teacher-1920");

    await page.click("#act-push");
    await until(page, (p) => p.textContent("#class-message").then((t) => t === "push: done on 4 sessions"), "pushes");
    for (const s of students) {
      const d = (await api(server, "GET", `/api/v1/sessions/${s.id}/disturbances`)).json.disturbances;
      assert.equal(d.length, 1, `${s.name} was pushed`);
    }

    await page.click("#act-lock");
    await until(page, (p) => p.getAttribute("#act-lock", "aria-pressed").then((v) => v === "true"), "locked");
    const refused = await api(server, "PATCH", `/api/v1/sessions/${students[0].id}/controller`, { params: { k1: 30 } },
      { token: students[0].token });
    assert.equal(refused.status, 403);
    assert.match(refused.json.error.message, /locked/);
    await page.click("#act-lock");
    await until(page, (p) => p.getAttribute("#act-lock", "aria-pressed").then((v) => v === "false"), "unlocked");
    assert.equal((await api(server, "PATCH", `/api/v1/sessions/${students[0].id}/controller`, { params: { k1: 30 } },
      { token: students[0].token })).status, 200);

    await page.click(`.card[data-id="${students[2].id}"] .remove`);
    await until(page, (p) => p.locator(".card").count().then((n) => n === 3), "three cards");
    assert.equal((await api(server, "GET", "/api/v1/sessions")).json.sessions.length, 3);
    const metrics = (await api(server, "GET", "/api/v1/metrics")).text;
    assert.equal(metric(metrics, "psplab_ws_clients"), 1, "the page watches the whole class through one socket");

    // a challenge file: every session runs it, the leaderboard ranks them, here and on a student's page
    const challenge = JSON.parse(readFileSync(join(repo, "assets/challenges/helix-payload.json"), "utf8"));
    challenge.duration = 4;
    challenge.timeline = challenge.timeline.filter((e) => e.time < 4);
    challenge.output.windows = [{ name: "all", from: 0, to: 4 }];
    const { file } = scenarioFile(challenge);
    await page.setInputFiles("#act-challenge", file);
    await until(page, (p) => p.locator("#leaderboard-rows tr").count().then((n) => n === 3), "three ranked rows");
    assert.deepEqual((await page.locator("#leaderboard-rows tr td:first-child").allTextContents()), ["1", "2", "3"]);
    const student = await openPage(browser.context, `${server.origin}/?session=${students[0].id}`);
    await until(student, (p) => p.locator("#leaderboard-rows tr").count().then((n) => n === 3), "the student's board");
    assert.equal(await student.locator("#leaderboard-rows tr[data-mine] td:nth-child(2)").textContent(), "Ada");
    await screenshot(page, "teacher-leaderboard");
    assert.deepEqual(unexpectedProblems(page), []);
  } finally {
    await browser.close();
    assert.equal(await server.stop(), 0);
  }
});
