// Learned rules and the session: save the main robot's rules (GET /controller/snapshot, kept in
// the page and downloaded), warm-start from them or from a rules file (PUT /controller/snapshot),
// and download the whole session as a scenario file (GET /session/scenario) for `psplab run`.
import { h, resultLine, download, onJsonFile } from "./dom.js";

export function rulesSection(ctx) {
  const line = resultLine("rules");
  let saved = null;  // the last snapshot body
  const file =
    h("input",
      { type: "file", accept: ".json,application/json", title: "a rules.json of psplab run or of a saved snapshot" });
  const warm =
    h("button",
      { disabled: true, dataset: { action: "warm-start" }, title: "load the saved rules into the running controller" },
      "warm-start from saved");

  const save = async () => {
    const r =
      await ctx.act(line, ctx.api.get("/controller/snapshot"), "save rules", (b) => `saved ${ruleCount(b)} rules`);
    if (!r.ok) return;
    saved = r.body;
    warm.disabled = !ctx.writable();
    download("psplab-rules.json", JSON.stringify(saved, null, 2));
  };
  warm.addEventListener(
    "click", () => saved && ctx.act(line, ctx.api.put("/controller/snapshot", { rules: saved }), "warm start"));
  onJsonFile(file, line, (body, f) => {
    saved = body;
    ctx.act(line, ctx.api.put("/controller/snapshot", { rules: body }), `warm start from ${f.name}`);
  });
  const scenario = async () => {
    const r = await ctx.act(line, ctx.api.get("/session/scenario"), "session scenario", () => "scenario downloaded");
    if (r.ok) download("psplab-session.json", JSON.stringify(r.body, null, 2));
  };
  const el = h(
    "fieldset", {}, h("legend", {}, "Rules and session"),
    h("div", { className: "row" },
      h("button", { onclick: save, dataset: { action: "save-rules" }, "data-read": "1" }, "save learned rules"), warm),
    h("div", { className: "row" }, h("label", {}, "warm-start from file ", file)),
    h("div", { className: "row" },
      h("button", { onclick: scenario, dataset: { action: "scenario" }, "data-read": "1" },
        "download session as scenario")),
    line);
  return { el, hasSaved: () => saved !== null, warm };
}

function ruleCount(body) {
  const sets = Array.isArray(body) ? body : body?.rules ?? body?.joints ?? [];
  return Array.isArray(sets) ? sets.reduce((n, s) => n + (Array.isArray(s?.rules) ? s.rules.length : 0), 0) : "the";
}
