// Simulation controls: pause, resume, single steps (while paused), reset and the speed factor.
import { h, resultLine } from "./dom.js";

const SPEEDS = ["0.1", "0.25", "0.5", "1", "2", "5", "10", "max"];

export function simSection(ctx) {
  const line = resultLine("sim");
  const steps = h("input", {
    type: "text",
    inputMode: "numeric",
    value: "10",
    size: 5,
    title: "control steps per click (only while paused)",
    name: "steps"
  });
  const speed = h("select", { name: "speed", title: "real-time factor: simulated seconds per wall second" },
    SPEEDS.map((s) => h("option", { value: s, selected: s === "1" }, s === "max" ? "as fast as possible" : `${s}×`)));
  const button = (label, run, title) =>
    h("button", { onclick: () => ctx.act(line, run(), label), title, dataset: { action: label } }, label);
  speed.addEventListener(
    "change",
    () => ctx.act(
      line, ctx.api.patch("/sim", { speed: speed.value === "max" ? "max" : Number(speed.value) }),
      `speed ${speed.value}`));
  const el = h(
    "fieldset", {}, h("legend", {}, "Simulation"),
    h("div", { className: "row" }, button("pause", () => ctx.api.post("/sim/pause")),
      button("resume", () => ctx.api.post("/sim/resume")),
      button(
        "step", () => ctx.api.post("/sim/step", { steps: Number(steps.value) }),
        "advance N control steps while paused"),
      steps,
      button(
        "reset", () => ctx.api.post("/sim/reset"),
        "back to t = 0: the robot at rest on the path, disturbances and plant changes cleared, " +
          "the controller back to its warm-start rules (none unless loaded); gains are kept")),
    h("div", { className: "row" }, h("label", {}, "speed ", speed)), line);
  return {
    el,
    /** Follows the server's speed (hello config, speed_changed events). */
    setSpeed(v) {
      const s = v === "max" ? "max" : String(v);
      if (SPEEDS.includes(s)) speed.value = s;
    },
  };
}
