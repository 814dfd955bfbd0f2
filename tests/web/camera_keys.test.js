// The dashboard by keyboard: Tab reaches every control of the page, the panel's included, each
// with a visible focus and none trapping it (the plots neither); a plot's legend entries toggle
// their series by Enter and Space; in the focused 3D view the arrows orbit the camera, + and −
// zoom, 1–3 pick the preset cameras. The animation switch stops the motion, and follows the
// system's prefers-reduced-motion.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startDashboard, snapshot, until } from "./lib/browser.js";

let session, page;
before(async () => {
  session = await startDashboard();
  ({ page } = session);
  await until(page, async () => (await snapshot(page)).writable && (await snapshot(page)).frames > 5, "the page");
  await until(page, () => page.$("#panel fieldset"), "the panel");
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

/** The camera's position and its distance from the orbit's target. */
const camera = () => page.evaluate(() => {
  const { camera, controls } = window.psplab.view;
  return { position: camera.position.toArray(), distance: camera.position.distanceTo(controls.target) };
});

test("Tab reaches every control, the panel's too, with a visible focus and no trap", async () => {
  const controls = await page.evaluate(() => {
    const all = document.querySelectorAll("a[href], button, select, input, textarea, summary, [tabindex]");
    return [...all].filter((el) => !el.disabled && el.tabIndex >= 0 && el.checkVisibility())
      .map((el, i) => (el.dataset.kbd = String(i)));
  });
  assert.ok(controls.length > 40, `${controls.length} controls`);
  // each focus Tab gives, recorded in the page with whether its outline shows
  await page.evaluate(() => {
    window.focused = [];
    document.addEventListener("focusin", (e) => {
      const el = e.target, style = getComputedStyle(el);
      const outline = style.outlineStyle !== "none" && parseFloat(style.outlineWidth) >= 2;
      window.focused.push({ kbd: el.dataset.kbd, what: `${el.tagName}#${el.id}`, inPanel: !!el.closest("#panel"),
        outline });
    });
    document.activeElement?.blur();
  });
  for (let k = 0; k < controls.length + 5; k++) await page.keyboard.press("Tab");
  const reached = (await page.evaluate(() => window.focused)).filter((f) => f.kbd !== undefined);
  for (const f of reached) assert.ok(f.outline, `${f.what} shows its focus`);
  const missed = controls.filter((id) => !reached.some((f) => f.kbd === id));
  assert.deepEqual(missed, [], "controls Tab does not reach");
  assert.ok(reached.filter((f) => f.inPanel).length > 30, "the panel's controls");
  assert.ok(reached.some((f) => f.what === "CANVAS#scene"), "the 3D view");
});

test("a plot's legend entry toggles its series by keyboard", async () => {
  const entry = '[data-chart="error"] .u-legend .u-series:first-child .u-label';
  const shown = () => page.evaluate(() => window.psplab.plots.charts[0].plot.series[1].show);
  await page.focus(entry);
  await page.keyboard.press("Enter");
  assert.equal(await shown(), false);
  assert.equal(await page.getAttribute(entry, "aria-pressed"), "false");
  await page.keyboard.press(" ");
  assert.equal(await shown(), true);
  assert.equal(await page.getAttribute(entry, "aria-pressed"), "true");
});

test("the 3D view's camera by keys: arrows orbit, + and − zoom, 1–3 the presets", async () => {
  await page.focus("#scene");
  await page.keyboard.press("1");
  const a = await camera();
  await page.keyboard.press("ArrowLeft");
  const b = await camera();
  assert.notDeepEqual(b.position, a.position, "ArrowLeft turns the camera");
  assert.ok(Math.abs(b.distance - a.distance) < 1e-9 && Math.abs(b.position[2] - a.position[2]) < 1e-9,
    "around the vertical");
  await page.keyboard.press("ArrowUp");
  assert.ok((await camera()).position[2] > b.position[2], "ArrowUp looks from higher");
  await page.keyboard.press("+");
  const c = await camera();
  assert.ok(c.distance < b.distance * 0.9, `+ zooms in: ${b.distance} → ${c.distance}`);
  await page.keyboard.press("-");
  assert.ok(Math.abs((await camera()).distance - b.distance) < 1e-9, "− zooms back out");
  await page.keyboard.press("2");
  const top = await camera();
  assert.ok(top.position[2] > 0.99 * top.distance, "2: the camera looks from above");
  await page.keyboard.press("1");
  const iso = await camera();
  assert.ok(iso.position.every((v, k) => Math.abs(v - a.position[k]) < 1e-9), "1: the isometric camera again");
  await page.keyboard.press("Tab");
  assert.notEqual(await page.evaluate(() => document.activeElement.id), "scene", "Tab leaves the 3D view");
});

test("the animation switch stops the motion; prefers-reduced-motion turns it off", async () => {
  // over 2 s: the frames the 3D view drew, and whether the plots' newest point moved on (not the
  // axis, which stands at the window's width until the run is that long)
  const newest = () =>
    page.evaluate(() => [window.psplab.view.frames, window.psplab.plots.charts[0].plot.data[0].at(-1)]);
  const motionOver2s = async () => {
    const before = await newest();
    await page.waitForTimeout(2000);
    const after = await newest();
    return { frames: after[0] - before[0], plotsMoved: after[1] > before[1] };
  };
  await page.click("#motion");
  assert.equal(await page.getAttribute("#motion", "aria-checked"), "false");
  await page.waitForTimeout(200);
  const off = await motionOver2s();
  assert.ok(off.frames <= 1 && !off.plotsMoved, `while off: ${JSON.stringify(off)}`);
  await page.click("#motion");
  assert.equal(await page.getAttribute("#motion", "aria-checked"), "true");
  const on = await motionOver2s();
  assert.ok(on.frames >= 3 && on.plotsMoved, `moving again: ${JSON.stringify(on)}`);
  await page.emulateMedia({ reducedMotion: "reduce" });
  await until(page, async () => (await page.getAttribute("#motion", "aria-checked")) === "false", "off when reduced");
  await page.emulateMedia({ reducedMotion: "no-preference" });
  await until(page, async () => (await page.getAttribute("#motion", "aria-checked")) === "true", "on again");
});
