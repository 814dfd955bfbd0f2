// The library (GET /api/v1/library): the server's saved runs, rule sets and sessions. Each entry
// loads (a run is replayed in this page's session, a rule set warm-starts its controller, a saved
// session is forked into a new student session, with a link to open it), is renamed to the name
// typed above, deleted, or downloaded (its /file, named by the server). "save this run", "save
// rules" and "save session" keep this page's session (its export, its controller's snapshot, its
// full state) under that name; an uploaded JSON file is a rule set when it is an array (rules.json)
// and a scenario otherwise, checked by the server like any other input. Every refusal is shown
// verbatim on the section's result line.
import { h, resultLine, onJsonFile } from "./dom.js";

const KINDS = [
  { kind: "runs", title: "Runs", load: "replay", hint: "reset this session into the run's scenario (t = 0)",
    done: (name) => `replaying '${name}' from t = 0` },
  { kind: "rules", title: "Rule sets", load: "warm-start", hint: "load these rules into this session's controller",
    done: (name, b) => `warm start from '${name}' at step ${b.step}` },
  { kind: "sessions", title: "Sessions", load: "fork", hint: "a new student session from it, at its step" },
];

export function librarySection(ctx) {
  const api = ctx.api;
  const line = resultLine("library");
  const name = h("input", { type: "text", maxLength: 80, placeholder: "name", dataset: { library: "name" },
    title: "the name to save, upload or rename to (1 to 80 characters)" });
  const upload = h("input", { type: "file", accept: ".json,application/json", dataset: { library: "upload" },
    title: "a scenario file (saved as a run) or a rules.json (saved as a rule set)" });
  const lists = Object.fromEntries(KINDS.map((k) => [k.kind, h("div", { className: "library-list",
    dataset: { libraryList: k.kind } })]));

  /** The name typed above, or `fallback`. */
  const typed = (fallback) => name.value.trim() || fallback;
  const act = async (request, what, ok) => {
    const reply = await ctx.act(line, request, what, ok);
    if (reply.ok) refresh();
    return reply;
  };
  const save = (kind, what) => act(api.server("POST", `/library/${kind}`, { name: typed(""), session: api.session }),
    what, (b) => `saved ${kind === "runs" ? "run" : kind === "rules" ? "rule set" : "session"} '${b.name}'`);

  const load = (k, entry) => {
    const path = `/library/${k.kind}/${entry.id}/load`;
    if (k.kind !== "sessions") {
      return act(api.server("POST", path, { session: api.session }), `${k.load} ${entry.name}`,
        (b) => k.done(entry.name, b));
    }
    return act(api.server("POST", path, { name: typed(entry.name) }), `fork ${entry.name}`,
      (b) => `forked '${entry.name}' into session ${b.id} `).then((reply) => {
      if (reply.ok) line.append(h("a", { href: reply.body.url, target: "_blank", dataset: { forked: reply.body.id } },
        "open it"));
      return reply;
    });
  };
  const row = (k, entry) => {
    const base = `/library/${k.kind}/${entry.id}`;
    const created = entry.created.replace("T", " ").slice(0, 19);
    return h("div", { className: "library-entry", dataset: { entry: `${k.kind}/${entry.id}`, name: entry.name } },
      h("span", { className: "library-name", title: `${entry.source}\n${created} UTC, ${entry.size} bytes` },
        entry.name),
      h("button", { onclick: () => load(k, entry), dataset: { action: "load" }, title: k.hint }, k.load),
      h("button", {
        onclick: () => act(api.server("PATCH", base, { name: typed("") }), `rename ${entry.name}`,
          (b) => `renamed '${entry.name}' to '${b.name}'`),
        dataset: { action: "rename" }, title: "rename it to the name typed above",
      }, "rename"),
      h("button", {
        onclick: () => act(api.server("DELETE", base), `delete ${entry.name}`, () => `deleted '${entry.name}'`),
        dataset: { action: "delete" }, title: "remove it from the library",
      }, "delete"),
      h("a", { href: `${api.root}${base}/file`, download: "", dataset: { action: "download" },
        title: k.kind === "rules" ? "its rules.json" : "its scenario file (psplab run replays it)" }, "download"));
  };
  const refresh = async () => {
    const r = await api.server("GET", "/library");
    for (const k of KINDS) {
      const entries = r.ok ? r.body[k.kind] : [];
      lists[k.kind].replaceChildren(...entries.map((e) => row(k, e)));
      if (!entries.length) lists[k.kind].replaceChildren(h("span", { className: "muted" }, "none yet"));
    }
    if (!r.ok) ctx.act(line, Promise.resolve(r), "library");
  };
  onJsonFile(upload, line, (body, f) => {
    const rules = Array.isArray(body);
    const entry = { name: typed(f.name.replace(/\.json$/i, "")), [rules ? "rules" : "scenario"]: body };
    act(api.server("POST", `/library/${rules ? "rules" : "runs"}`, entry), `upload ${f.name}`,
      (b) => `uploaded ${f.name} as ${rules ? "rule set" : "run"} '${b.name}'`);
  });

  const el = h("fieldset", { dataset: { section: "library" } }, h("legend", {}, "Library"),
    h("div", { className: "row" }, name),
    h("div", { className: "row" },
      h("button", { onclick: () => save("runs", "save this run"), dataset: { action: "save-run" },
        title: "this session's scenario so far (its export) and its figures now" }, "save this run"),
      h("button", { onclick: () => save("rules", "save rules"), dataset: { action: "library-save-rules" },
        title: "the main robot's learned rules" }, "save rules"),
      h("button", { onclick: () => save("sessions", "save session"), dataset: { action: "save-session" },
        title: "this session's full state, to fork new sessions from" }, "save session")),
    h("div", { className: "row" }, h("label", {}, "upload scenario or rules ", upload)),
    ...KINDS.flatMap((k) => [h("div", { className: "unit" }, k.title), lists[k.kind]]),
    h("div", { className: "row" },
      h("button", { onclick: refresh, dataset: { action: "library-refresh", read: "1" } }, "refresh")),
    line);
  return { el, refresh };
}
