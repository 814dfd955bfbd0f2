// The dashboard on a phone (390×844 and 360×740, touch): one column — status bar, 3D view, tool
// error plot, panel — with nothing wider than the screen, controls tall enough to tap, a one-finger
// drag that orbits the camera, a pinch that zooms it, and the robot drawn.
import { test, before, after } from "node:test";
import assert from "node:assert/strict";
import { startDashboard, screenshot, snapshot, until, paintedPixels } from "./lib/browser.js";

const PHONE = { width: 390, height: 844, isMobile: true, hasTouch: true };
const TAP_PX = 40;

let session, page, touch;
before(async () => {
  session = await startDashboard([], PHONE);
  ({ page } = session);
  touch = await page.context().newCDPSession(page);
  await until(page, async () => (await snapshot(page)).connection === "live", "a live connection");
  await until(page, async () => (await snapshot(page)).frames > 5 && (await page.$("#panel fieldset")), "the page");
});
after(async () => {
  const { problems, code } = await session.stop();
  assert.equal(code, 0);
  assert.deepEqual(problems, [], "no console errors");
});

/** The page's width, the boxes of its parts (page coordinates) and what sticks out on the right. */
const layout = () => page.evaluate(() => {
  const box = (el) => {
    const r = el.getBoundingClientRect();
    return { left: r.left + scrollX, right: r.right + scrollX, top: r.top + scrollY, width: r.width };
  };
  const parts = ["#status", "#scene", '[data-chart="error"]', "#panel"];
  const wide =
    [...document.querySelectorAll("body *")].filter((el) => el.getBoundingClientRect().right > innerWidth + 1);
  return {
    scrollWidth: document.documentElement.scrollWidth,
    clientWidth: document.documentElement.clientWidth,
    innerWidth,
    boxes: parts.map((p) => ({ part: p, ...box(document.querySelector(p)) })),
    wide: wide.slice(0, 5).map((el) => `${el.tagName}#${el.id}.${el.className}`),
  };
});

/** One column at `width`: no horizontal scroll, the parts in order down the page, each as wide as the screen. */
async function assertOneColumn(width) {
  const l = await layout();
  assert.equal(l.clientWidth, width, "the layout viewport is the device's width");
  assert.equal(l.innerWidth, width, "not zoomed out to fit a wider page");
  assert.ok(l.scrollWidth <= l.innerWidth, `page ${l.scrollWidth} px wide at a ${l.innerWidth} px viewport`);
  assert.deepEqual(l.wide, [], "elements past the right edge");
  for (const b of l.boxes) {
    assert.ok(b.left < 16 && b.right <= width, `${b.part} spans ${b.left}–${b.right} px`);
    assert.ok(b.width > 0.85 * width, `${b.part} is ${b.width} px wide`);
  }
  for (let i = 1; i < l.boxes.length; i++)
    assert.ok(l.boxes[i].top > l.boxes[i - 1].top, `${l.boxes[i].part} below ${l.boxes[i - 1].part}`);
}

/** The main robot's platform is painted where it projects to. */
async function assertRobotDrawn() {
  await page.waitForTimeout(300);
  const at = await page.evaluate(() => window.psplab.platformOnCanvas());
  const platform = await paintedPixels(page, at, 15);
  assert.ok(platform.painted > 0.1 * platform.total, `platform: ${platform.painted} of ${platform.total} painted`);
}

/** The main camera: its position and its distance from the orbit's target. */
const camera = () => page.evaluate(() => {
  const { camera, controls } = window.psplab.view;
  return { position: camera.position.toArray(), distance: camera.position.distanceTo(controls.target) };
});

/** A gesture through the browser's input pipeline (CDP touch events): a path [[x0, y0], [x1, y1]] per finger. */
async function gesture(paths, steps = 12) {
  const at = (s) => paths.map(([[x0, y0], [x1, y1]], id) => ({ id, x: x0 + (x1 - x0) * s, y: y0 + (y1 - y0) * s }));
  await touch.send("Input.dispatchTouchEvent", { type: "touchStart", touchPoints: at(0) });
  for (let i = 1; i <= steps; i++)
    await touch.send("Input.dispatchTouchEvent", { type: "touchMove", touchPoints: at(i / steps) });
  await touch.send("Input.dispatchTouchEvent", { type: "touchEnd", touchPoints: [] });
  await page.waitForTimeout(300);
}

/** The 3D canvas' centre in viewport coordinates (scrolled to the top). */
async function canvasCentre() {
  await page.evaluate(() => scrollTo(0, 0));
  const r = await page.evaluate(() => document.getElementById("scene").getBoundingClientRect().toJSON());
  return [r.left + r.width / 2, r.top + r.height / 2];
}

test("at 390 px one column: status bar, 3D view, tool error plot, panel; no horizontal scroll", async () => {
  await assertOneColumn(PHONE.width);
  const view = await page.evaluate(() => document.getElementById("scene").getBoundingClientRect().height);
  assert.ok(view > 0.3 * PHONE.height && view < 0.75 * PHONE.height, `3D view ${view} px tall`);
  await screenshot(page, "phone-390");
});

test("buttons, selects and fields of the panel and the view are tall enough to tap", async () => {
  const small = await page.$$eval("#panel button, #panel select, #panel input, #panel textarea, #view-overlay button, "
    + "#view-overlay select, .plot-bar button, .plot-bar select", (els, min) => els
    .filter((el) => el.getClientRects().length > 0 && el.getBoundingClientRect().height < min)
    .map((el) => `${el.tagName} ${el.name || el.textContent.trim()}: ${el.getBoundingClientRect().height} px`), TAP_PX);
  assert.deepEqual(small, [], `controls under ${TAP_PX} px tall`);
  const fonts = await page.$$eval("#panel input, #panel select, #panel textarea",
    (els) => els.filter((el) => parseFloat(getComputedStyle(el).fontSize) < 16).map((el) => el.name));
  assert.deepEqual(fonts, [], "fields under 16 px text (iOS zooms into them)");
});

test("a one-finger drag orbits the camera, a pinch zooms it; the robot is drawn", async () => {
  const [x, y] = await canvasCentre();
  const a = await camera();
  await gesture([[[x - 50, y - 60], [x + 50, y + 60]]]);
  const b = await camera();
  const moved = Math.hypot(...b.position.map((v, i) => v - a.position[i]));
  assert.ok(moved > 0.05 * a.distance, `the camera moved ${moved} m at ${a.distance} m from the target`);
  assert.ok(Math.abs(b.distance - a.distance) < 0.01 * a.distance, "an orbit keeps the distance");
  await gesture([[[x - 30, y], [x - 110, y]], [[x + 30, y], [x + 110, y]]]);
  const c = await camera();
  assert.ok(c.distance < 0.8 * b.distance, `a pinch apart zooms in: ${b.distance} → ${c.distance} m`);
  await assertRobotDrawn();
  await screenshot(page, "phone-touched");
  await page.click('[data-camera="iso"]');
});

test("at 360 px still one column, the plots as wide as the screen, the robot drawn", async () => {
  await page.setViewportSize({ width: 360, height: 740 });
  const chart = () =>
    page.evaluate(() => document.querySelector('[data-chart="error"] canvas').getBoundingClientRect().right);
  await until(page, async () => (await chart()) <= 360, "the error plot fitted to 360 px");
  await assertOneColumn(360);
  await assertRobotDrawn();
  await screenshot(page, "phone-360");
});
