// Write access: on a token-protected server the page without a token shows the panel disabled
// with the reason, and the page opened with ?token=… can change the simulation.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startServer, api } from "../api/lib/server.js";
import { launch, openPage, screenshot, snapshot, until, unexpectedProblems } from "./lib/browser.js";

const TOKEN = "browser-test-token-1";
let server, browser;
const pages = [];
before(async () => {
  server = await startServer(["--token", TOKEN]);
  browser = await launch();
});
after(async () => {
  const problems = pages.flatMap((p) => unexpectedProblems(p));
  await browser?.close();
  assert.equal(await server.stop(), 0);
  assert.deepEqual(problems, [], "no console errors");
});

/** The enabled state of the panel's changing controls. */
function controls(page) {
  return page.evaluate(() =>
    [...document.querySelectorAll("#panel-body button, #panel-body input, #panel-body select")]
      .filter((el) => !el.dataset.read)
      .map((el) => el.disabled));
}

test("without a token the panel is disabled and says why", async () => {
  const page = await openPage(browser.context, server.origin + "/");
  pages.push(page);
  await until(
    page, async () => (await snapshot(page)).connection === "live" && (await page.$("[data-param=\"k1\"]")),
    "the panel");
  await page.waitForTimeout(500);
  assert.equal((await snapshot(page)).writable, false);
  assert.equal(await page.isVisible("#panel-lock"), true);
  assert.match(await page.textContent("#panel-lock"), /disabled: this server needs a token .*\?token=/);
  const disabled = await controls(page);
  assert.ok(
    disabled.length > 20 && disabled.every(Boolean),
    `${disabled.filter((d) => !d).length} of ${disabled.length} controls enabled`);
  await screenshot(page, "panel-locked");
});

test("with ?token= the panel is enabled and a change goes through", async () => {
  const page = await openPage(browser.context, `${server.origin}/?token=${TOKEN}`);
  pages.push(page);
  await until(page, async () => (await snapshot(page)).writable, "write access");
  assert.equal(await page.isVisible("#panel-lock"), false);
  assert.ok((await controls(page)).some((d) => !d));
  await page.selectOption('[name="speed"]', "2");
  await page.waitForFunction(() => /applied at step/.test(document.querySelector('[data-result="sim"]').textContent));
  assert.equal((await api(server, "GET", "/api/v1/sim")).json.speed, 2);
});

test("a wrong token is refused and the panel stays disabled", async () => {
  const page = await openPage(browser.context, `${server.origin}/?token=not-the-token`);
  pages.push(page);
  await until(page, async () => (await snapshot(page)).connection === "live" && (await page.isVisible("#panel-lock")) &&
    /refused/.test(await page.textContent("#panel-lock")), "the refusal");
  assert.equal((await snapshot(page)).writable, false);
});
