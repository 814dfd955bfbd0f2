// Measures the dashboard in headless Chromium (software WebGL, SwiftShader) against a real
// `psplab serve`: the page's load time (navigation start → load event, and → the first robot pose
// drawn from the stream) and the 3D view's frames per second with the main robot alone and with
// three ghosts. Not a test: it prints numbers.
//   node tests/web/tools/measure.mjs [--seconds 10] [--width 1400 --height 900]
import { startServer, api } from "../../api/lib/server.js";
import { launch, openPage, snapshot, until } from "../lib/browser.js";

const arg = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 ? Number(process.argv[i + 1]) : fallback;
};
const seconds = arg("seconds", 10);
const width = arg("width", 1400), height = arg("height", 900);

async function fps(page) {
  const a = await snapshot(page);
  const t0 = Date.now();
  await page.waitForTimeout(seconds * 1000);
  const b = await snapshot(page);
  return (b.frames - a.frames) / ((Date.now() - t0) / 1000);
}

const server = await startServer(["--rate-limit", "0"]);
const browser = await launch({ width, height });
try {
  const page = await openPage(browser.context, server.url);
  await until(page, async () => (await snapshot(page)).frames > 0 && (await snapshot(page)).time !== null, "the first pose");
  const load = await page.evaluate(() => {
    const nav = performance.getEntriesByType("navigation")[0];
    return { domContentLoaded: nav.domContentLoadedEventEnd, load: nav.loadEventEnd, firstPose: window.psplab.app.firstPoseAt };
  });
  await page.waitForTimeout(2000);
  const alone = await fps(page);
  for (const kind of ["pid", "smc", "sofnn"]) await api(server, "POST", "/api/v1/ghosts", { controller: { kind } });
  await until(page, async () => (await snapshot(page)).figures.length === 4, "three ghosts drawn");
  await page.waitForTimeout(1000);
  const ghosts = await fps(page);
  const canvas = await page.evaluate(() => [document.getElementById("scene").width, document.getElementById("scene").height]);
  console.log(JSON.stringify({
    viewport: `${width}x${height}`, canvas: canvas.join("x"), seconds,
    load_ms: { dom_content_loaded: Math.round(load.domContentLoaded), load_event: Math.round(load.load), first_robot_pose: Math.round(load.firstPose) },
    fps: { main_robot: Number(alone.toFixed(1)), with_three_ghosts: Number(ghosts.toFixed(1)) },
  }, null, 2));
} finally {
  await browser.close();
  await server.stop();
}
