// The Demos menu: the server's shipped scenarios (GET /api/v1/demos), each loaded into the live
// session with one click — its file fetched (GET /api/v1/demos/{name}) and posted to
// POST /api/v1/session/scenario, which resets the session into it and plays its timeline from t = 0.
import { h, resultLine } from "./dom.js";

export function demosSection(ctx) {
  const line = resultLine("demo");
  const list = h("div", { className: "demo-list" });
  const load = async (demo) => {
    const file = await ctx.api.get(`/demos/${encodeURIComponent(demo.name)}`);
    const request = file.ok ? ctx.api.post("/session/scenario", file.body) : Promise.resolve(file);
    return ctx.act(line, request, `demo ${demo.name}`, (b) => `loaded ${b.scenario.title || b.scenario.name}: t = 0`);
  };
  const refresh = async () => {
    const r = await ctx.api.get("/demos");
    const demos = r.ok ? r.body.demos : [];
    list.replaceChildren(...demos.map((d) => h("button", {
      onclick: () => load(d), dataset: { demo: d.name }, title: `${d.description}\n(resets the session into ${d.name})`,
    }, d.title)));
    if (!demos.length) {
      list.replaceChildren(h("span", { className: "muted" }, "this server has no demos (psplab serve --demos DIR)"));
    }
  };
  const el = h("fieldset", {}, h("legend", {}, "Demos"),
    h("div", { className: "unit" }, "each one restarts the session from t = 0 and plays its story"), list, line);
  return { el, refresh };
}
