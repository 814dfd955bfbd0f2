// Joining a class from a phone: the class link's page takes a name, starts an own session forked
// from the teacher's and lands on its dashboard, which says whose robot it is and writes to that
// session only (with the token the browser keeps: a reload returns to the same robot).
import { test } from "node:test";
import assert from "node:assert/strict";
import { api, startServer } from "../api/lib/server.js";
import { launch, openPage, screenshot, until, unexpectedProblems } from "./lib/browser.js";

test("a student joins from a phone, gets an own robot, and a reload returns to it", async () => {
  const teacher = "class-teacher-token";
  const server = await startServer(["--token", teacher]);
  const browser = await launch({ width: 390, height: 844, isMobile: true, hasTouch: true });
  try {
    const link = new URL(await server.classLink());
    assert.match(link.search, /^\?class=[0-9A-HJKMNP-TV-Z]{10}$/);  // Crockford base 32, 50 bits
    const page = await openPage(browser.context, `${server.origin}/join${link.search}`);
    assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= innerWidth), "no horizontal scroll");
    const button = await page.locator("#join-button").boundingBox();
    assert.ok(button.height >= 44, `the button is ${button.height} px tall`);
    await screenshot(page, "join-phone");

    await page.fill("#join-name", "Ada");
    await Promise.all([page.waitForURL(/\/\?session=[0-9a-f]{8}$/), page.click("#join-button")]);
    const session = new URL(page.url()).searchParams.get("session");
    assert.equal(await until(page, (p) => p.textContent("#st-session"), "the owner's name"), "Ada's robot");
    const listed = (await api(server, "GET", "/api/v1/sessions")).json.sessions;
    assert.deepEqual(listed.map((s) => s.name), ["teacher", "Ada"]);
    assert.equal(listed[1].id, session);
    await until(page, (p) => p.evaluate(() => window.psplab.snapshot().robots?.length > 0), "the robot on the page");

    // a reload finds the token in the browser's storage: the page still writes its own session
    await page.reload({ waitUntil: "load" });
    assert.equal(await until(page, (p) => p.textContent("#st-session"), "the owner's name again"), "Ada's robot");
    const pause = await page.evaluate(async () => (await window.psplab.api.post("/sim/pause")).status);
    assert.equal(pause, 200, "the reloaded page still writes its session");
    assert.equal((await api(server, "GET", `/api/v1/sessions/${session}/state`)).json.paused, true);
    assert.equal((await api(server, "GET", "/api/v1/state")).json.paused, false, "the teacher's robot runs on");

    // the class link again: it offers the robot the browser already has
    await page.goto(`${server.origin}/join${link.search}`, { waitUntil: "load" });
    await page.locator("#join-back").waitFor({ state: "visible" });
    assert.equal(await page.getAttribute("#join-back-link", "href"), `/?session=${session}`);
    assert.deepEqual(unexpectedProblems(page), []);

    const wrong = await openPage(browser.context, `${server.origin}/join?class=000000`);
    await wrong.fill("#join-name", "Eve");
    await wrong.click("#join-button");
    await until(wrong, (p) => p.textContent("#join-message").then((t) => /not this class's code/.test(t)),
      "the refusal");
  } finally {
    await browser.close();
    assert.equal(await server.stop(), 0);
  }
});
