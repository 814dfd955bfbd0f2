// The recent samples of every robot: one ring of rows per robot (all of a row's numbers, as the
// server sent them), long enough for the widest plot window. Written by the decode step (and,
// older rows, by the history fill), read by the plots, the 3D view and the CSV export.

export class RobotSamples {
  /** @param {number} rowSize numbers per row  @param {number} capacity rows kept */
  constructor(rowSize, capacity) {
    this.rowSize = rowSize;
    this.capacity = capacity;
    this.data = new Float64Array(rowSize * capacity);
    this.start = 0;   // ring index of the oldest row
    this.length = 0;  // rows held
  }

  clear() {
    this.start = 0;
    this.length = 0;
  }

  /** Appends `count` rows from `rows` (count × rowSize). */
  push(rows, count) {
    for (let i = 0; i < count; i++) {
      const slot = (this.start + this.length) % this.capacity;
      this.data.set(rows.subarray(i * this.rowSize, (i + 1) * this.rowSize), slot * this.rowSize);
      if (this.length < this.capacity) this.length += 1;
      else this.start = (this.start + 1) % this.capacity;
    }
  }

  /**
   * Puts the rows of `rows` (count × rowSize, oldest first) whose `stepColumn` is below the first
   * held row's before it: older rows from GET /history. When they do not all fit, the oldest go.
   */
  prepend(rows, count, stepColumn) {
    const first = this.length ? this.value(0, stepColumn) : Infinity;
    let older = 0;
    while (older < count && rows[older * this.rowSize + stepColumn] < first) older++;
    const kept = Math.min(older, this.capacity - this.length);
    const data = new Float64Array(this.rowSize * this.capacity);
    data.set(rows.subarray((older - kept) * this.rowSize, older * this.rowSize));
    for (let i = 0; i < this.length; i++) data.set(this.row(i), (kept + i) * this.rowSize);
    this.data = data;
    this.start = 0;
    this.length += kept;
  }

  /** Field `column` of the i-th row held (0 = oldest). */
  value(i, column) {
    return this.data[((this.start + i) % this.capacity) * this.rowSize + column];
  }

  /** A copy of the i-th row. */
  row(i) {
    const at = ((this.start + i) % this.capacity) * this.rowSize;
    return this.data.slice(at, at + this.rowSize);
  }

  /** Index of the first row whose `column` is ≥ x (rows are ordered by step, so by time). */
  lowerBound(column, x) {
    let lo = 0, hi = this.length;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.value(mid, column) < x) lo = mid + 1;
      else hi = mid;
    }
    return lo;
  }
}

export class SampleStore {
  /** @param {object} layout from sampleLayout()  @param {number} capacity rows per robot */
  constructor(layout, capacity) {
    this.layout = layout;
    this.capacity = capacity;
    /** @type {Map<number, RobotSamples>} robot id → its rows (0 = main robot, k = ghost k) */
    this.robots = new Map();
  }

  robot(id) {
    let r = this.robots.get(id);
    if (!r) {
      r = new RobotSamples(this.layout.size, this.capacity);
      this.robots.set(id, r);
    }
    return r;
  }

  /** Rows of one robot from a state frame. A step that goes backwards means the run was reset. */
  add(id, rows, count) {
    if (count === 0) return;
    const r = this.robot(id);
    if (r.length && rows[this.layout.step] <= r.value(r.length - 1, this.layout.step)) r.clear();
    r.push(rows, count);
  }

  /** Rows of one robot from GET /history: those older than the rows held go before them. */
  prepend(id, rows, count) {
    if (count > 0) this.robot(id).prepend(rows, count, this.layout.step);
  }

  clear() {
    this.robots.clear();
  }

  drop(id) {
    this.robots.delete(id);
  }

  /** The newest row of a robot, or null. */
  latest(id) {
    const r = this.robots.get(id);
    return r && r.length ? r.row(r.length - 1) : null;
  }
}
