// The editable parameters of each trajectory kind, with units, defaults and meanings from
// engine/trajectory.hpp (docs/model.md §4). GET /api/v1/schema lists the kinds but not their parameters,
// so they are described here; the server still validates every value and names what it refuses.
// "vec3" fields are [x, y, z] in metres of the base frame {B}; the waypoints' list is edited as JSON.

const RADIUS = { name: "radius", unit: "m", default: 0.03, meaning: "radius, in (0, 0.2]" };
const PERIOD = { name: "period", unit: "s", default: 4, meaning: "time of one revolution, in [0.1, 3600]" };
const PHASE = {
  name: "phase",
  unit: "rad",
  default: 0,
  meaning: "start angle about the centre from base +x, in [−2π, 2π]"
};
const CLOCKWISE = { name: "clockwise", type: "bool", default: false, meaning: "direction seen from above" };
const RAMP = {
  name: "ramp_in",
  unit: "s",
  default: 0.5,
  meaning: "time to leave rest, and the blend time from the current path onto this one (minimum-jerk)"
};

export const TRAJECTORY_FIELDS = {
  circle: [
    {name: "centre", unit: "m", type: "vec3", default: [0, 0, 0.4], meaning: "centre of the horizontal circle, {B}"},
    RADIUS,
    PERIOD,
    PHASE,
    CLOCKWISE,
    RAMP,
  ],
  helix: [
    {name: "centre_xy", unit: "m", type: "vec2", default: [0, 0], meaning: "axis of the helix in the base plane"},
    RADIUS,
    PERIOD,
    PHASE,
    {name: "z_start", unit: "m", default: 0.38, meaning: "height of the start point"},
    {name: "rise", unit: "m", default: 0.04, meaning: "height gained over the turns, in [−0.4, 0.4]"},
    {name: "turns", unit: "", default: 3, meaning: "revolutions of the rise"},
    CLOCKWISE,
    RAMP,
  ],
  point: [
    {name: "position", unit: "m", type: "vec3", default: [0, 0, 0.4], meaning: "tool position to hold, {B}"},
    RAMP,
  ],
  figure_eight: [
    {name: "centre", unit: "m", type: "vec3", default: [0, 0, 0.4], meaning: "centre of the eight, {B}"},
    {name: "x_amplitude", unit: "m", default: 0.03, meaning: "half the extent along base x, in (0, 0.2]"},
    {name: "y_amplitude", unit: "m", default: 0.015, meaning: "half the extent along base y, in (0, 0.2]"},
    {name: "period", unit: "s", default: 6, meaning: "time of one full eight, in [0.1, 3600]"},
    RAMP,
  ],
  waypoints: [
    {name: "start", unit: "m", type: "vec3", default: [0, 0, 0.4], meaning: "where the path starts at t = 0"},
    {
      name: "points",
      type: "json",
      unit: "",
      default: [
        {position: [0.03, 0, 0.4], duration: 1}, {position: [0.03, 0.03, 0.4], duration: 1},
        {position: [0, 0.03, 0.4], duration: 1}, {position: [0, 0, 0.4], duration: 1}
      ],
      meaning: "[{position: [x, y, z] m, duration: s, dwell?: s}, …] — minimum-jerk segments",
    },
    RAMP,
  ],
};
