// The robots' colours (web/src/scene/robot_colors.js) stay apart for colour-blind vision: under
// simulated protanopia, deuteranopia and tritanopia (Machado et al. 2009, severity 1, in linear
// RGB) every two of them differ by ΔE*ab ≥ 15 in CIELAB, each has 3:1 against white (WCAG 1.4.11),
// and every ghost's plot lines have a dash pattern of their own besides the colour.
import { test } from "node:test";
import assert from "node:assert/strict";
import { robotCss, robotDash } from "../../web/src/scene/robot_colors.js";

const VISION = {
  protanopia: [[0.152286, 1.052583, -0.204868], [0.114503, 0.786281, 0.099216], [-0.003882, -0.048116, 1.051998]],
  deuteranopia: [[0.367322, 0.860646, -0.227968], [0.280085, 0.672501, 0.047413], [-0.01182, 0.04294, 0.968881]],
  tritanopia: [[1.255528, -0.076749, -0.178779], [-0.078411, 0.930809, 0.147602], [0.004733, 0.691367, 0.3039]],
};
const ROBOTS = [0, 1, 2, 3, 4];

/** Linear RGB of "#rrggbb". */
const linear = (css) => [1, 3, 5].map((i) => {
  const c = parseInt(css.slice(i, i + 2), 16) / 255;
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
});

/** CIELAB (D65) of a linear RGB colour. */
function lab([r, g, b]) {
  const f = (t) => (t > 0.008856 ? Math.cbrt(t) : 7.787 * t + 16 / 116);
  const x = f((0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047), y = f(0.2126 * r + 0.7152 * g + 0.0722 * b);
  const z = f((0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883);
  return [116 * y - 16, 500 * (x - y), 200 * (y - z)];
}

const seen = (m, rgb) => m.map((row) => Math.min(1, Math.max(0, row[0] * rgb[0] + row[1] * rgb[1] + row[2] * rgb[2])));
const luminance = ([r, g, b]) => 0.2126 * r + 0.7152 * g + 0.0722 * b;

test("every two robots' colours differ by ΔE ≥ 15 under protan, deutan and tritan vision", () => {
  for (const [vision, m] of Object.entries(VISION)) {
    for (const a of ROBOTS) for (const b of ROBOTS.filter((b) => b > a)) {
      const [la, lb] = [a, b].map((id) => lab(seen(m, linear(robotCss(id)))));
      const d = Math.hypot(...la.map((v, k) => v - lb[k]));
      assert.ok(d >= 15, `${vision}: robots ${a} (${robotCss(a)}) and ${b} (${robotCss(b)}) ΔE ${d.toFixed(1)}`);
    }
  }
});

test("each colour has 3:1 against white; each ghost its own dash pattern, the main robot a solid line", () => {
  for (const id of ROBOTS) {
    const ratio = 1.05 / (luminance(linear(robotCss(id))) + 0.05);
    assert.ok(ratio >= 3, `robot ${id} ${robotCss(id)}: ${ratio.toFixed(2)}:1`);
  }
  assert.equal(robotDash(0), undefined);
  const dashes = ROBOTS.slice(1).map((id) => robotDash(id).join(","));
  assert.equal(new Set(dashes).size, dashes.length, `ghost dashes ${dashes.join(" | ")}`);
});
