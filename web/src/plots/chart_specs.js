// What each live plot shows: its title, unit and series, per joint j (0-based) and per robot.
// A series reads one column of a robot's rows, scaled (e.g. metres → micrometres).
import { robotCss, robotDash } from "../scene/robot_colors.js";

/**
 * The charts for layout L, the selected joint j, the robots present (0 first) and their labels.
 * @returns {{ id, title, unit, series: {label, robot, column, scale, stroke, dash?}[] }[]}
 */
export function chartSpecs(L, j, robots, labelOf) {
  const ghosts = robots.filter((id) => id !== 0);
  const ghostSeries = (column, what) =>
    ghosts.map((g) => ({ label: `${labelOf(g)} ${what}`, robot: g, column, scale: 1, stroke: robotCss(g),
      dash: robotDash(g) }));
  const J = j + 1;
  return [
    {
      id: "error",
      title: "Tool-tip error",
      unit: "µm",
      series: [
        { label: `${labelOf(0)} error`, robot: 0, column: L.error, scale: 1e6, stroke: robotCss(0) },
        ...ghosts.map((g) => ({ label: `${labelOf(g)} error`, robot: g, column: L.error, scale: 1e6,
          stroke: robotCss(g), dash: robotDash(g) })),
      ],
    },
    {
      id: "angle",
      title: `Motor ${J} angle: desired vs actual`,
      unit: "rad",
      series: [
        { label: `Θref${J}`, robot: 0, column: L.theta_ref[j], scale: 1, stroke: "#222", dash: [6, 4] },
        { label: `Θ${J}`, robot: 0, column: L.theta[j], scale: 1, stroke: robotCss(0) },
        ...ghostSeries(L.theta[j], `Θ${J}`),
      ],
    },
    {
      id: "torque",
      title: `Motor ${J} torque and its FNN and SMC parts`,
      unit: "N·m",
      series: [
        { label: `τ${J}`, robot: 0, column: L.tau[j], scale: 1, stroke: robotCss(0) },
        { label: `u_fnn${J}`, robot: 0, column: L.u_fnn[j], scale: 1, stroke: "#2a9d3f" },
        { label: `u_smc${J}`, robot: 0, column: L.u_smc[j], scale: 1, stroke: "#7b1fa2", dash: [4, 3] },
        ...ghostSeries(L.tau[j], `τ${J}`),
      ],
    },
    {
      id: "rules",
      title: "Fuzzy rules per joint",
      unit: "rules",
      series: [
        { label: "R1", robot: 0, column: L.rules[0], scale: 1, stroke: "#b35900" },
        { label: "R2", robot: 0, column: L.rules[1], scale: 1, stroke: "#e07a1f" },
        { label: "R3", robot: 0, column: L.rules[2], scale: 1, stroke: "#f2b880" },
        ...ghosts.flatMap((g) => [0, 1, 2].map((k) => ({
                                                 label: `${labelOf(g)} R${k + 1}`,
                                                 robot: g,
                                                 column: L.rules[k],
                                                 scale: 1,
                                                 stroke: robotCss(g),
                                                 dash: k ? [2 + 2 * k, 3] : undefined
                                               }))),
      ],
    },
    {
      id: "surface",
      title: `Sliding variable s${J}`,
      unit: "rad/s",
      series: [
        { label: `s${J}`, robot: 0, column: L.s[j], scale: 1, stroke: robotCss(0) },
        ...ghostSeries(L.s[j], `s${J}`),
      ],
    },
  ];
}
