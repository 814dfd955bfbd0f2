// The tool-tip error in the unit that fits it: micrometres up to 1000 µm, millimetres above
// (a lost robot is "70.18 mm", not "70175.22 µm").

/** The status bar's readout of `metres`: { value: "2.05", unit: "µm" } or { value: "70.18", unit: "mm" }. */
export function errorReadout(metres) {
  const um = metres * 1e6;
  return um > 1000 ? { value: (um / 1000).toFixed(2), unit: "mm" } : { value: um.toFixed(2), unit: "µm" };
}

/** The error to say aloud, as a range rather than every fluctuation: "under 1 µm", "2 µm", "350 µm", "70 mm". */
export function spokenError(metres) {
  const um = metres * 1e6;
  if (um < 1) return "under 1 µm";
  const [v, unit] = um > 1000 ? [um / 1000, "mm"] : [um, "µm"];
  return `${Number(v.toPrecision(v < 10 ? 1 : 2))} ${unit}`;
}
