// Disturbances with their magnitudes: a push on the platform or the tool tip, a torque step on one
// motor (POST /disturbances), and plant changes — payload, sensor noise, an actuator fault — as
// timeline actions (POST /actions); "clear" removes every disturbance (DELETE /disturbances).
import { h, resultLine } from "./dom.js";

function num(value, title, name) {
  return h("input", { type: "text", inputMode: "decimal", value: String(value), size: 5, title, name });
}

function parsed(input) {
  const t = input.value.trim();
  return t !== "" && Number.isFinite(Number(t)) ? Number(t) : t;
}

function axisVector(axis, magnitude) {
  const v = [0, 0, 0];
  v["xyz".indexOf(axis)] = magnitude;
  return v;
}

export function disturbanceSection(ctx, schema) {
  const payloadDefault = schema.robot.payload_mass;  // [kg] the robot's default payload
  const line = resultLine("disturbance");
  const pushForce = num(40, "force [N], each component within ±1000 N", "push_force");
  const pushAxis = h("select", { name: "push_axis", "aria-label": "push direction" },
    ["x", "y", "z"].map((a) => h("option", { value: a }, `+${a}`)));
  // A horizontal force at P is mostly taken by the joints (3 DOF: height and tilt); at the tool tip
  // it tilts the platform, as the shipped push scenario does.
  const pushWhere =
    h("select", { name: "push_channel", title: "where the force acts" },
      h("option", { value: "tool_force" }, "platform, at the tool tip"),
      h("option", { value: "platform_wrench" }, "platform, at its centre P"));
  const pushTime = num(0.05, "impulse duration [s]", "push_duration");
  const motors = () => [0, 1, 2].map((j) => h("option", { value: String(j) }, `motor ${j + 1}`));
  const motor = h("select", { name: "torque_motor", "aria-label": "motor of the torque step" }, motors());
  const torque = num(0.05, "torque [N·m], within ±10 N·m", "torque");
  const torqueTime = num(0.5, "step duration [s]", "torque_duration");
  const payload =
    num(3 * payloadDefault, `payload mass at the tool tip [kg], in [0, 20] (default ${payloadDefault})`, "payload");
  const noiseAngle = num(1e-4, "standard deviation of measured motor angles [rad], in [0, 10]", "noise_angle");
  const noiseRate = num(0, "standard deviation of measured motor rates [rad/s], in [0, 1000]", "noise_rate");
  const faultMotor = h("select", { name: "fault_motor", "aria-label": "faulty motor" }, motors());
  const faultFactor = num(0.5, "torque factor of the faulty motor, in [0, 1] (1 = healthy)", "fault_factor");

  const push = () => ctx.act(
    line, ctx.api.post("/disturbances", {
      channel: pushWhere.value,
      profile: "impulse",
      force: axisVector(pushAxis.value, parsed(pushForce)),
      duration: parsed(pushTime),
    }),
    `push ${pushForce.value} N +${pushAxis.value}`);
  const step = () => ctx.act(
    line, ctx.api.post("/disturbances", {
      channel: "motor_torque",
      profile: "step",
      torque: [0, 1, 2].map((j) => (j === Number(motor.value) ? parsed(torque) : 0)),
      duration: parsed(torqueTime),
    }),
    `torque step on motor ${Number(motor.value) + 1}`);
  const action = (body, what) => () => ctx.act(line, ctx.api.post("/actions", body()), what);
  const button = (label, run, name, title) => h("button", { onclick: run, dataset: { action: name }, title }, label);

  const el = h(
    "fieldset", {}, h("legend", {}, "Disturbances"),
    h("div", { className: "row" }, button("push", push, "push", "a force impulse"), pushForce, "N", pushAxis, pushWhere,
      pushTime, "s"),
    h("div", { className: "row" }, button("torque step", step, "torque"), motor, torque, "N·m", torqueTime, "s"),
    h("div", { className: "row" },
      button("payload", action(() => ({ payload: parsed(payload) }), `payload ${payload.value} kg`), "payload"),
      payload, "kg"),
    h("div", { className: "row" },
      button(
        "sensor noise",
        action(() => ({ noise: { angle_std: parsed(noiseAngle), rate_std: parsed(noiseRate) } }), "sensor noise"),
        "noise"),
      noiseAngle, "rad", noiseRate, "rad/s"),
    h("div", { className: "row" },
      button(
        "actuator fault",
        action(
          () => ({ fault: [0, 1, 2].map((j) => (j === Number(faultMotor.value) ? parsed(faultFactor) : 1)) }),
          "actuator fault"),
        "fault"),
      faultMotor, "×", faultFactor),
    h("div", { className: "row" },
      button("clear disturbances", () => ctx.act(line, ctx.api.delete("/disturbances"), "clear disturbances"), "clear"),
      button(
        "heal plant",
        action(
          () => ({ payload: payloadDefault, noise: { angle_std: 0, rate_std: 0 }, fault: [1, 1, 1] }),
          "payload, noise and faults back to the defaults"),
        "heal", `payload ${payloadDefault} kg, no sensor noise, no fault`)),
    line);
  return { el };
}
