// A uPlot plugin that draws the session's events as vertical lines on the time axis: changes,
// disturbances, added rules and faults, each in its colour (the legend is in the plot bar).

export const MARKER_COLORS = { change: "#1e6fd9", disturbance: "#d62828", rule: "#2a9d3f", fault: "#7b1fa2" };

/** @param {() => {time: number, cls: string}[]} events the markers to draw (read at each redraw) */
export function eventMarkersPlugin(events) {
  return {
    hooks: {
      draw: [
        (u) => {
          const { ctx } = u;
          const { left, top, width, height } = u.bbox;
          const [x0, x1] = [u.scales.x.min, u.scales.x.max];
          ctx.save();
          ctx.beginPath();
          ctx.rect(left, top, width, height);
          ctx.clip();
          // Rules (thin, frequent) first, so changes, disturbances and faults stay on top.
          const all = events();
          for (const e of [...all.filter((x) => x.cls === "rule"), ...all.filter((x) => x.cls !== "rule")]) {
            if (e.time < x0 || e.time > x1) continue;
            const x = Math.round(u.valToPos(e.time, "x", true)) + 0.5;
            ctx.strokeStyle = MARKER_COLORS[e.cls] ?? "#888";
            ctx.lineWidth = e.cls === "rule" ? 1 : 2 * devicePixelRatio;
            ctx.globalAlpha = e.cls === "rule" ? 0.5 : 0.9;
            ctx.beginPath();
            ctx.moveTo(x, top);
            ctx.lineTo(x, top + height);
            ctx.stroke();
          }
          ctx.restore();
        },
      ],
    },
  };
}
