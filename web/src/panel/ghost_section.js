// Comparison robots ("ghosts"): up to the server's maximum extra robots that run in lockstep with
// the main one, differing only in controller (POST/DELETE /api/v1/ghosts).
import { h, resultLine } from "./dom.js";
import { CONTROLLER_NAMES } from "./controller_section.js";
import { robotCss } from "../scene/robot_colors.js";

export function ghostSection(ctx, schema) {
  const line = resultLine("ghost");
  const kind =
    h("select", { name: "ghost_kind" },
      Object.keys(schema.controllers)
        .map((k) => h("option", { value: k, selected: k === "pid" }, CONTROLLER_NAMES[k] ?? k)));
  const list = h("div", { className: "ghost-list" });
  const add = () => ctx.act(line, ctx.api.post("/ghosts", { controller: { kind: kind.value } }), `ghost ${kind.value}`,
    (b) => `ghost ${b.robot ?? ""} added at step ${b.step}`).then((r) => r.ok && refresh());

  const refresh = async () => {
    const r = await ctx.api.get("/ghosts");
    if (!r.ok) return [];
    list.replaceChildren(...r.body.ghosts.map(
      (g) =>
        h("div", { className: "row", dataset: { ghost: g.robot } },
          h("span", { className: "swatch", style: `background:${robotCss(g.robot)}` }),
          `ghost ${g.robot}: ${CONTROLLER_NAMES[g.controller.kind] ?? g.controller.kind}${
            g.fault ? ` — stopped: ${g.fault}` : ""}`,
          h("button", {
            onclick: () => ctx.act(line, ctx.api.delete(`/ghosts/${g.robot}`), `remove ghost ${g.robot}`).then(refresh),
            dataset: { action: "remove-ghost" }
          },
            "remove"))));
    return r.body.ghosts;
  };

  const el =
    h("fieldset", {}, h("legend", {}, "Ghost robots"),
      h("div", { className: "row" }, h("label", {}, "controller ", kind),
        h("button", {
          onclick: add,
          dataset: { action: "add-ghost" },
          title: "a second robot, same path and disturbances, other controller"
        },
          "add ghost")),
      list, line);
  return { el, refresh };
}
