// axe-core in a page: injects the pinned axe.min.js and runs the WCAG 2.1 A and AA rules.
import { createRequire } from "node:module";

const axeScript = createRequire(import.meta.url).resolve("axe-core/axe.min.js");
const WCAG21 = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa"];

/** The WCAG 2.1 A/AA violations of `page` as short lines "rule: target: why"; [] when none. */
export async function wcagViolations(page) {
  if (!(await page.evaluate(() => "axe" in window))) await page.addScriptTag({ path: axeScript });
  const violations = await page.evaluate(
    async (tags) => (await window.axe.run(document, { runOnly: { type: "tag", values: tags } })).violations, WCAG21);
  const why = (v, n) => n.any[0]?.message ?? v.help;
  return violations.flatMap((v) => v.nodes.map((n) => `${v.id}: ${n.target.join(" ")}: ${why(v, n)}`));
}
