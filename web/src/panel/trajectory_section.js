// The trajectory: its kind and parameters (panel/trajectory_fields.js), sent as a trajectory
// object with PUT /api/v1/trajectory; the server blends onto it over ramp_in and names the point
// where an unreachable path would leave the workspace.
import { h, resultLine } from "./dom.js";
import { TRAJECTORY_FIELDS } from "./trajectory_fields.js";

function inputFor(f, value) {
  const title = `${f.name}: ${f.meaning}${f.unit ? `\nunit: ${f.unit}` : ""}\ndefault: ${JSON.stringify(f.default)}`;
  if (f.type === "bool") return h("input", { type: "checkbox", checked: !!value, title, name: f.name });
  if (f.type === "json") return h("textarea", { rows: 3, cols: 28, title, name: f.name, value: JSON.stringify(value) });
  const text = Array.isArray(value) ? value.join(", ") : String(value);
  return h("input", { type: "text", value: text, title, name: f.name });
}

function readInput(f, input) {
  if (f.type === "bool") return input.checked;
  if (f.type === "json") {
    try {
      return JSON.parse(input.value);
    } catch {
      return input.value;  // the server names what is wrong with it
    }
  }
  const parts = input.value.split(",").map((s) => s.trim());
  const num = (s) => (s !== "" && Number.isFinite(Number(s)) ? Number(s) : s);
  return f.type === "vec3" || f.type === "vec2" ? parts.map(num) : num(parts[0]);
}

export function trajectorySection(ctx, kinds) {
  const line = resultLine("trajectory");
  const kind = h("select", { name: "trajectory_kind" }, kinds.map((k) => h("option", { value: k }, k)));
  const fields = h("div", {});
  let inputs = [];
  const fill = (current) => {
    const specs = TRAJECTORY_FIELDS[kind.value] ?? [];
    fields.replaceChildren();
    inputs = specs.map((f) => {
      const value =
        current && current.kind === kind.value && current[f.name] !== undefined ? current[f.name] : f.default;
      const input = inputFor(f, value);
      fields.append(
        h("div", { className: "field" }, h("label", { title: input.title }, f.name), input,
          h("span", { className: "unit" }, f.unit ?? "")));
      return { f, input };
    });
  };
  kind.addEventListener("change", () => fill(null));
  const apply = () => {
    const body = { kind: kind.value };
    for (const { f, input } of inputs) body[f.name] = readInput(f, input);
    ctx.act(line, ctx.api.put("/trajectory", body), `trajectory ${kind.value}`);
  };
  const el =
    h("fieldset", {}, h("legend", {}, "Trajectory"),
      h("div", { className: "row" }, h("label", {}, "kind ", kind),
        h("button", { onclick: apply, dataset: { action: "trajectory" } }, "apply")),
      fields, line);
  return {
    el,
    /** Shows the trajectory the server runs (hello config, change events). */
    set(current) {
      if (current?.kind && kinds.includes(current.kind)) kind.value = current.kind;
      fill(current);
    },
  };
}
