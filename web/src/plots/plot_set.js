// The live plots (uPlot): one chart per spec of chart_specs.js over a sliding time window of the
// main robot's clock, ghosts as extra series aligned by step, event markers on the time axis,
// and a pause that freezes what is drawn while samples keep arriving.
import uPlot from "uplot";
import { chartSpecs } from "./chart_specs.js";
import { eventMarkersPlugin } from "./event_markers.js";

const HEIGHT = 150;
const MAX_EVENTS = 2000;

/** The y axis' width [CSS px] that fits its longest tick label ("100,000" too), as in uPlot's autosize example. */
function yAxisSize(self, values, axisIdx, cycleNum) {
  const axis = self.axes[axisIdx];
  if (cycleNum > 1) return axis._size;
  const longest = (values ?? []).reduce((a, v) => (String(v).length > a.length ? String(v) : a), "");
  self.ctx.font = axis.font[0];
  return Math.ceil(axis.ticks.size + axis.gap + self.ctx.measureText(longest).width / devicePixelRatio) + 4;
}

/** uPlot's legend entries toggle their series on a click only: as buttons, Enter and Space toggle them too. */
function keyboardLegend(plot) {
  const rows = [...plot.root.querySelectorAll(".u-legend .u-series")];
  const first = plot.series.length - rows.length;  // the series of the first row: 1 when time has none
  rows.forEach((row, k) => {
    const label = row.querySelector(".u-label"), i = first + k;
    if (i === 0 || !label) return;  // 0: the time axis
    label.tabIndex = 0;
    label.setAttribute("role", "button");
    const sync = () => label.setAttribute("aria-pressed", String(plot.series[i].show));
    sync();
    row.firstChild.addEventListener("click", sync);  // after uPlot's own handler on that cell
    label.addEventListener("keydown", (e) => {
      if (e.key !== "Enter" && e.key !== " ") return;
      e.preventDefault();
      plot.setSeries(i, { show: !plot.series[i].show });
      sync();
    });
  });
}

export class PlotSet {
  /** @param {HTMLElement} container */
  constructor(container) {
    this.container = container;
    this.charts = [];       // { spec, plot: uPlot, box }
    this.window = 10;       // [s]
    this.joint = 0;
    this.paused = false;
    this.robots = [0];
    this.events = [];       // { time, cls, description }
    this.points = 0;        // samples in the error chart at the last refresh (tests read it)
    this.xRange = [0, this.window];
    new ResizeObserver(() => this.resize()).observe(container);
  }

  /** @param {object} layout  @param {(id: number) => string} labelOf  robot label ("DGFNC", "ghost 1 PID") */
  configure(layout, labelOf) {
    this.layout = layout;
    this.labelOf = labelOf;
    this.rebuild();
  }

  setRobots(ids) {
    const sorted = [...ids].sort((a, b) => a - b);
    if (sorted.join() === this.robots.join()) return;
    this.robots = sorted;
    this.rebuild();
  }

  /** Rebuilds the series (a robot's label changed, e.g. its controller). */
  relabel() {
    this.rebuild();
  }

  setJoint(j) {
    this.joint = j;
    this.rebuild();
  }

  setWindow(seconds) {
    this.window = seconds;
  }

  setPaused(paused) {
    this.paused = paused;
  }

  addEvent(time, cls, description) {
    this.events.push({ time, cls, description });
    if (this.events.length > MAX_EVENTS) this.events.splice(0, this.events.length - MAX_EVENTS);
  }

  clearEvents() {
    this.events = [];
  }

  rebuild() {
    if (!this.layout) return;
    for (const c of this.charts) {
      c.plot.destroy();
      c.box.remove();
    }
    const width = this.width();
    this.charts = chartSpecs(this.layout, this.joint, this.robots, this.labelOf).map((spec) => {
      const box = document.createElement("div");
      box.className = "plot";
      box.dataset.chart = spec.id;
      const h = document.createElement("h3");
      h.textContent = `${spec.title} [${spec.unit}]`;
      box.append(h);
      this.container.append(box);
      const opts = {
        width,
        height: HEIGHT,
        pxAlign: 0,
        cursor: { drag: { x: false, y: false } },
        legend: { live: false },
        scales: { x: { time: false, range: () => this.xRange } },
        axes: [{ label: "t [s]", size: 34, labelSize: 14 }, { size: yAxisSize }],
        series: [
          { label: "t" }, ...spec.series.map((s) => ({
                                               label: s.label,
                                               stroke: s.stroke,
                                               width: 1.25,
                                               dash: s.dash,
                                               points: { show: false },
                                               spanGaps: false
                                             }))
        ],
        plugins: [eventMarkersPlugin(() => this.events)],
      };
      const plot = new uPlot(opts, [[], ...spec.series.map(() => [])], box);
      keyboardLegend(plot);
      // A name for screen readers; the figures are in the data table (plots/data_table.js).
      plot.ctx.canvas.setAttribute("role", "img");
      plot.ctx.canvas.setAttribute("aria-label", `plot of ${h.textContent} against time: ${
        spec.series.map((s) => s.label).join(", ")}; the data table under the plots gives the figures`);
      return { spec, plot, box };
    });
  }

  width() {
    return Math.max(200, this.container.clientWidth - 12);
  }

  resize() {
    const width = this.width();
    for (const c of this.charts) c.plot.setSize({ width, height: HEIGHT });
  }

  /** Redraws every chart from `store` (does nothing while paused). */
  refresh(store) {
    if (this.paused || !this.layout) return;
    const L = this.layout;
    const main = store.robots.get(0);
    if (!main || !main.length) return;
    const tEnd = main.value(main.length - 1, L.time);
    this.xRange = [Math.max(0, tEnd - this.window), Math.max(tEnd, this.window)];
    const from = main.lowerBound(L.time, tEnd - this.window);
    const n = main.length - from;
    const x = new Float64Array(n);
    const steps = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      x[i] = main.value(from + i, L.time);
      steps[i] = main.value(from + i, L.step);
    }
    const aligned = new Map();  // ghost id → its ring index per main row (−1: none)
    for (const id of this.robots) {
      if (id === 0) continue;
      const g = store.robots.get(id);
      const index = new Int32Array(n).fill(-1);
      if (g && g.length) {
        let k = g.lowerBound(L.step, steps[0]);
        for (let i = 0; i < n && k < g.length; i++) {
          while (k < g.length && g.value(k, L.step) < steps[i]) k++;
          if (k < g.length && g.value(k, L.step) === steps[i]) index[i] = k;
        }
      }
      aligned.set(id, { g, index });
    }
    for (const c of this.charts) {
      const data = [x];
      for (const s of c.spec.series) {
        if (s.robot === 0) {
          const y = new Float64Array(n);
          for (let i = 0; i < n; i++) y[i] = main.value(from + i, s.column) * s.scale;
          data.push(y);
        } else {
          const { g, index } = aligned.get(s.robot);
          const y = new Array(n);
          for (let i = 0; i < n; i++) y[i] = index[i] < 0 ? null : g.value(index[i], s.column) * s.scale;
          data.push(y);
        }
      }
      c.plot.setData(data);
    }
    this.points = n;
  }

  /** All charts stacked on one canvas with their titles (for the PNG export). */
  toCanvas() {
    const scale = devicePixelRatio || 1;
    const canvases = this.charts.map(
      (c) => ({ title: c.box.querySelector("h3").textContent, canvas: c.plot.ctx.canvas, legend: c.spec.series }));
    const titleH = 18 * scale, legendH = 16 * scale;
    const w = Math.max(...canvases.map((c) => c.canvas.width));
    const h = canvases.reduce((sum, c) => sum + titleH + c.canvas.height + legendH, 0);
    const out = document.createElement("canvas");
    out.width = w;
    out.height = h;
    const ctx = out.getContext("2d");
    ctx.fillStyle = "#fff";
    ctx.fillRect(0, 0, w, h);
    let y = 0;
    for (const c of canvases) {
      ctx.fillStyle = "#000";
      ctx.font = `${12 * scale}px sans-serif`;
      ctx.fillText(c.title, 4 * scale, y + 13 * scale);
      y += titleH;
      ctx.drawImage(c.canvas, 0, y);
      y += c.canvas.height;
      let x = 60 * scale;
      for (const s of c.legend) {
        ctx.fillStyle = s.stroke;
        ctx.fillRect(x, y + 5 * scale, 12 * scale, 3 * scale);
        ctx.fillStyle = "#000";
        ctx.fillText(s.label, x + 16 * scale, y + 11 * scale);
        x += (24 + 7 * s.label.length) * scale;
      }
      y += legendH;
    }
    return out;
  }
}
