// Helpers of the browser tests: Debian's chromium driven headless by playwright-core, with WebGL
// in software (SwiftShader), a fresh profile per launch, console errors collected, screenshots
// kept under build/test-artifacts/web/.
import { chromium } from "playwright-core";
import { mkdtempSync, mkdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { repo, startServer, TIMEOUT } from "../../api/lib/server.js";

/** Where the screenshots go (ctest keeps them after the run). */
export const artifacts = process.env.PSPLAB_ARTIFACTS ?? join(repo, "build", "test-artifacts", "web");

const ARGS = [
  "--no-sandbox",
  "--disable-gpu",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--no-first-run",
  "--use-gl=angle",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
  "--disable-renderer-backgrounding",
  "--disable-background-timer-throttling",
  "--disable-backgrounding-occluded-windows",
];

/**
 * Launches chromium with a fresh user-data-dir. Returns { context, close() }.
 * @param {object} [o] { width, height, isMobile, hasTouch } (a phone: isMobile and hasTouch)
 */
export async function launch({ width = 1400, height = 900, isMobile = false, hasTouch = false } = {}) {
  const profile = mkdtempSync(join(tmpdir(), "psplab-chromium-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.PSPLAB_CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: ARGS,
    viewport: { width, height },
    isMobile,
    hasTouch,
    acceptDownloads: true,
    timeout: TIMEOUT * 2,
  });
  context.setDefaultTimeout(TIMEOUT);
  return {
    context,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * Opens `url` in a new page and records its console errors, page errors and failed requests
 * in `page.problems` (the tests assert it stays empty).
 */
export async function openPage(context, url) {
  const page = await context.newPage();
  page.problems = [];
  page.on("console", (m) => {
    if (m.type() === "error") page.problems.push(`console: ${m.text()}`);
  });
  page.on("pageerror", (e) => page.problems.push(`page error: ${e.message}`));
  page.on("requestfailed", (r) => {
    // A WebSocket or fetch cut by a server restart is expected in the reconnect test; files are not.
    if (r.resourceType() !== "websocket" && r.resourceType() !== "fetch")
      page.problems.push(`request failed: ${r.url()} ${r.failure()?.errorText}`);
  });
  await page.goto(url, { waitUntil: "load" });
  return page;
}

/** Saves a screenshot as build/test-artifacts/web/NAME.png and returns its path. */
export async function screenshot(page, name) {
  mkdirSync(artifacts, { recursive: true });
  const path = join(artifacts, `${name}.png`);
  await page.screenshot({ path });
  return path;
}

/** The dashboard's state summary (window.psplab.snapshot()). */
export function snapshot(page) {
  return page.evaluate(() => window.psplab.snapshot());
}

/** Polls `fn(page)` until it returns a truthy value; the last value otherwise. */
export async function until(page, fn, what, ms = TIMEOUT) {
  const end = Date.now() + ms;
  let last;
  while (Date.now() < end) {
    last = await fn(page);
    if (last) return last;
    await page.waitForTimeout(200);
  }
  throw new Error(`timed out waiting for ${what} (last: ${JSON.stringify(last)})`);
}

/**
 * Console lines the browser itself prints for answers the page expects and handles: a refused
 * REST call (shown in the panel verbatim) and, while a server restarts, the failed reconnects.
 */
export function unexpectedProblems(page, { restarting = false } = {}) {
  const reconnects = new RegExp(
    [
      "WebSocket connection to .* failed", "ERR_CONNECTION_REFUSED", "Failed to fetch", "ERR_CONNECTION_RESET",
      "ERR_EMPTY_RESPONSE",
    ].join("|"));
  return page.problems.filter((p) => {
    if (/the server responded with a status of 4\d\d/.test(p)) return false;
    if (restarting && reconnects.test(p)) return false;
    return true;
  });
}

/**
 * Counts the pixels of the 3D canvas that differ from its clear colour inside a square of
 * `half` CSS pixels around (x, y) (CSS pixels of the canvas).
 */
export function paintedPixels(page, [x, y], half = 30) {
  return page.evaluate(({ x, y, half }) => {
    const src = document.getElementById("scene");
    const scale = src.width / src.getBoundingClientRect().width;
    const c = document.createElement("canvas");
    c.width = src.width;
    c.height = src.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(src, 0, 0);
    const x0 = Math.max(0, Math.round((x - half) * scale)), y0 = Math.max(0, Math.round((y - half) * scale));
    const w = Math.min(c.width - x0, Math.round(2 * half * scale)),
          h = Math.min(c.height - y0, Math.round(2 * half * scale));
    const d = ctx.getImageData(x0, y0, w, h).data;
    let painted = 0;
    for (let i = 0; i < d.length; i += 4)
      if (Math.abs(d[i] - 0xf3) + Math.abs(d[i + 1] - 0xf4) + Math.abs(d[i + 2] - 0xf6) > 24) painted++;
    return { painted, total: w * h };
  }, { x, y, half });
}

/**
 * A real `psplab serve …serverArgs`, a fresh chromium (`device`: launch()'s options) and the
 * dashboard open in it.
 * `stop()` closes both and returns the problems the page logged (see unexpectedProblems) and the
 * server's exit code; a test may replace `server` (restart) before.
 */
export async function startDashboard(serverArgs = [], device = {}) {
  const session = { server: await startServer(serverArgs), browser: await launch(device) };
  session.page = await openPage(session.browser.context, session.server.url);
  session.stop = async (options) => {
    const problems = unexpectedProblems(session.page, options);
    await session.browser.close();
    const code = session.server ? await session.server.stop() : 0;
    return { problems, code };
  };
  return session;
}

/** startDashboard(serverArgs) once its page writes and the simulation has run half a second. */
export async function startRunningDashboard(serverArgs) {
  const session = await startDashboard(serverArgs);
  await until(session.page, async (p) => (await snapshot(p)).writable && (await snapshot(p)).time > 0.5,
    "a running, writable page");
  return session;
}
