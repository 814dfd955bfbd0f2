// One numeric field generated from a parameter spec of GET /api/v1/schema
// ({name, unit, min, max, min_exclusive, max_exclusive, default, integer, meaning}): the range,
// unit and default go into its tooltip. The value is sent as typed: the server judges it, and its
// refusal is shown verbatim.
import { h, resultLine } from "./dom.js";

function rangeText(spec) {
  const lo = spec.min === null || spec.min === undefined ? "−∞" : spec.min;
  const hi = spec.max === null || spec.max === undefined ? "∞" : spec.max;
  return `${spec.min_exclusive ? "(" : "["}${lo}, ${hi}${spec.max_exclusive ? ")" : "]"}`;
}

/** The tooltip of a spec. */
export function specTooltip(spec) {
  return `${spec.name}: ${spec.meaning}\nunit: ${spec.unit || "–"}   range: ${rangeText(spec)}${
    spec.integer ? " (whole numbers)" : ""}   default: ${spec.default}`;
}

/**
 * @param {object} spec
 * @param {number} value                  the current value
 * @param {(value: number|string, line: HTMLElement) => void} onChange  called on Enter or leaving the field
 * @returns {{ el: HTMLElement, input: HTMLInputElement, set(v: number): void }}
 */
export function paramField(spec, value, onChange) {
  const title = specTooltip(spec);
  const input = h("input", {
    type: "text",
    inputMode: "decimal",
    value: String(value),
    title,
    name: spec.name,
    dataset: { param: spec.name },
    "aria-label": `${spec.name} [${spec.unit || "-"}]`,
  });
  const line = resultLine(spec.name);
  let last = input.value;
  const commit = () => {
    if (input.value === last) return;
    last = input.value;
    const text = input.value.trim();
    const number = Number(text);
    onChange(text !== "" && Number.isFinite(number) ? number : text, line);
  };
  input.addEventListener("change", commit);
  input.addEventListener("keydown", (e) => e.key === "Enter" && commit());
  const el = h("div", { className: "field" },
    h("label", { title }, spec.name),
    input,
    h("span", { className: "unit", title }, spec.unit || ""),
    line);
  return {
    el,
    input,
    set(v) {
      if (document.activeElement !== input) input.value = last = String(v);
    },
  };
}
