// The controller: its kind (DGFNC, PID, SMC, SOFNN), a preset of that kind (DGFNC: psplab's robust
// defaults or the paper's controller) and its gains, one field per parameter of GET /api/v1/schema
// for that kind. A gain or preset goes to every joint or to one (PATCH /controller).
import { h, resultLine } from "./dom.js";
import { paramField } from "./param_field.js";

export const CONTROLLER_NAMES = { dgfnc: "DGFNC", pid: "PID", smc: "SMC", sofnn: "SOFNN (pruning)" };

export function controllerSection(ctx, schema) {
  const line = resultLine("controller");
  const kinds = Object.keys(schema.controllers);
  const kind =
    h("select", { name: "controller_kind" }, kinds.map((k) => h("option", { value: k }, CONTROLLER_NAMES[k] ?? k)));
  const joint =
    h("select", { name: "joint", title: "which joints a gain change applies to" },
      h("option", { value: "all" }, "all joints"),
      [0, 1, 2].map((j) => h("option", { value: String(j) }, `joint ${j + 1}`)));
  const preset = h("select", { name: "controller_preset" });
  const presetLine = resultLine("controller_preset");
  const gains = h("div", { className: "gains" });
  let current = null;  // GET /controller body: { kind, params: [{name: value} × 3] }
  let fields = [];

  const build = () => {
    gains.replaceChildren();
    if (!current) return;
    preset.replaceChildren(...(schema.presets?.[current.kind] ?? []).map((p) =>
      h("option", { value: p.name, title: p.meaning }, p.name)),
      h("option", { value: "", disabled: true, title: "the gains match no preset" }, "custom"));
    showPreset();
    const j = joint.value === "all" ? 0 : Number(joint.value);
    fields = (schema.controllers[current.kind] ?? []).map((spec) => {
      const value = current.params[j]?.[spec.name] ?? spec.default;
      const f = paramField(spec, value, (v, fieldLine) => {
        const body = { params: { [spec.name]: v } };
        if (joint.value !== "all") body.joint = Number(joint.value);
        ctx
          .act(
            fieldLine, ctx.api.patch("/controller", body),
            `${spec.name} = ${v}${joint.value === "all" ? "" : ` (joint ${Number(joint.value) + 1})`}`)
          .then((r) => r.ok && refresh());
      });
      gains.append(f.el);
      return { spec, f };
    });
  };

  // The preset whose every value the shown joint's gains equal, or "custom".
  const showPreset = () => {
    const j = joint.value === "all" ? 0 : Number(joint.value);
    const gains = current?.params[j] ?? {};
    const match = (schema.presets?.[current?.kind] ?? []).find((p) =>
      Object.entries(p.params).every(([name, value]) => gains[name] === value));
    preset.value = match ? match.name : "";
  };

  const refresh = async () => {
    const r = await ctx.api.get("/controller");
    if (!r.ok) return;
    const rebuild = !current || current.kind !== r.body.kind;
    current = r.body;
    kind.value = current.kind;
    if (rebuild) build();
    else {
      const j = joint.value === "all" ? 0 : Number(joint.value);
      for (const { spec, f } of fields) f.set(current.params[j]?.[spec.name] ?? spec.default);
      showPreset();
    }
  };

  joint.addEventListener("change", build);
  const applyPreset = () => {
    const body = { preset: preset.value };
    if (joint.value !== "all") body.joint = Number(joint.value);
    ctx.act(presetLine, ctx.api.patch("/controller", body), `preset ${preset.value}`).then((r) => r.ok && refresh());
  };
  const switchKind = () => ctx.act(line, ctx.api.patch("/controller", { kind: kind.value }), `controller ${kind.value}`)
                             .then((r) => r.ok && refresh());
  const el =
    h("fieldset", {}, h("legend", {}, "Controller"),
      h("div", { className: "row" }, h("label", {}, "kind ", kind),
        h("button", {
          onclick: switchKind,
          dataset: { action: "controller" },
          title: "switch every joint to this controller at its default gains"
        },
          "switch")),
      line,
      h("div", { className: "row" },
        h("label", { title: "a named set of every gain: hover an entry for what it is" }, "preset ", preset),
        h("button", {
          onclick: applyPreset,
          dataset: { action: "controller_preset" },
          title: "set every gain of the chosen joints to the preset's values"
        },
          "apply")),
      presetLine,
      h("div", { className: "row" }, h("label", {}, "gains for ", joint),
        h("span", { className: "unit" }, "Enter applies; hover a name for its meaning")),
      gains);
  return { el, refresh, kind: () => current?.kind };
}
