// The robot in words: the live region under the 3D view says "tracking, error … µm, rules …" at
// most every 5 s, "recovering from a push" at once when the robot is pushed, "lost: …" at once
// when it faults; the data table gives every plotted series' value now and its minute's range; the
// plots' y axes fit their labels, the status bar's error turns to mm.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { api } from "../api/lib/server.js";
import { startRunningDashboard, screenshot, snapshot, until } from "./lib/browser.js";

let session, server, page;
before(async () => {
  session = await startRunningDashboard(["--rate-limit", "0", "--loop-timing", "modelled"]);
  ({ server, page } = session);
  // every text the live region takes from here on, with the page's clock
  await page.evaluate(() => {
    const el = document.getElementById("robot-summary");
    window.summaries = [];
    new MutationObserver(() => window.summaries.push({ at: performance.now(), text: el.textContent }))
      .observe(el, { childList: true, characterData: true, subtree: true });
  });
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

const summaries = () => page.evaluate(() => window.summaries);  // [{ at: performance.now() [ms], text }]
const TRACKING = /^tracking, error (under 1|\d+) µm, rules \d+\/\d+\/\d+$/;

test("a polite live region: tracking at most every 5 s, a push at once, tracking again", async () => {
  assert.equal(await page.getAttribute("#robot-summary", "role"), "status");
  assert.equal(await page.getAttribute("#scene", "aria-describedby"), "robot-summary");
  await until(page, async () => TRACKING.test(await page.textContent("#robot-summary")), "tracking");
  await page.waitForTimeout(6000);
  const pushedAt = await page.evaluate(() => performance.now());
  await page.click('[data-action="push"]');
  await until(page, async () => (await page.textContent("#robot-summary")) === "recovering from a push",
    "recovering from a push");
  const seen = await summaries();
  const recovering = seen.find((s) => s.text === "recovering from a push");
  // at once: well within the 5 s between two summaries of one class
  assert.ok(recovering.at - pushedAt < 3000, `said ${recovering.at - pushedAt} ms after the push`);
  // before the push: two summaries of one class (tracking, recovering…) at least 5 s apart
  const before = seen.filter((s) => s.at < pushedAt && s.text), cls = (s) => s.text.split(/[ ,:]/)[0];
  assert.ok(before.some((s) => TRACKING.test(s.text)), JSON.stringify(before));
  for (let i = 1; i < before.length; i++) {
    if (cls(before[i]) === cls(before[i - 1]))
      assert.ok(before[i].at - before[i - 1].at >= 4900, `too soon: ${JSON.stringify(before)}`);
  }
  await until(page, async () => TRACKING.test(await page.textContent("#robot-summary")), "tracking again", 10_000);
});

test("a fault: 'lost: …' at once, and the data table shows the error's minute", async () => {
  assert.equal((await api(server, "POST", "/api/v1/actions", { fault: [0, 1, 1] })).status, 200);
  await until(page, async () => (await snapshot(page)).faults.includes(0), "the fault banner");
  const lostAt = await page.evaluate(() => performance.now());
  const text = await until(page, async () => {
    const t = await page.textContent("#robot-summary");
    return t.startsWith("lost: ") ? t : null;
  }, "lost", 2000);
  assert.match(text, /^lost: .*tilt limit/);
  assert.ok((await page.evaluate(() => performance.now())) - lostAt < 2000);
  assert.match(await page.textContent("#st-error-unit"), /^mm$/, "a lost robot's error in mm");
  // each plot's y axis is as wide as its longest tick label needs ("100,000" µm of a lost robot's error)
  const axes = await page.evaluate(() => window.psplab.plots.charts.map(({ plot }) => {
    const axis = plot.axes[1], ctx = plot.ctx;
    ctx.font = axis.font[0];
    const widest = Math.max(...(axis._values ?? []).map((v) => ctx.measureText(String(v)).width / devicePixelRatio));
    return { labels: axis._values, need: axis.ticks.size + axis.gap + widest, size: axis._size };
  }));
  for (const a of axes) assert.ok(a.size >= a.need, `y axis ${a.size} px for ${JSON.stringify(a)}`);
  assert.ok(axes[0].labels.some((v) => String(v).length >= 6), `the error plot's labels ${axes[0].labels}`);

  await page.click("#data-view summary");
  const row = await until(page, () => page.$$eval("#data-rows tr", (rows) => rows.map((r) =>
    [...r.children].map((c) => c.textContent)).find((r) => r[0] === "Tool-tip error: DGFNC error")),
    "the error's row");
  const [now, min, max] = row.slice(2).map(Number);
  assert.equal(row[1], "µm");
  assert.ok(min <= now && now <= max && max > 1000, `error now ${now}, min ${min}, max ${max} µm`);
  assert.match(await page.textContent("#data-caption"), /over the last 60 s/);
  await screenshot(page, "robot-summary-lost");
});
