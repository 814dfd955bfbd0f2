// The time the 3D view shows, and each robot's interpolated state at it. Samples arrive in bursts
// (one state frame every ~1/60 s); the view runs a little behind the newest sample on a clock that
// advances at the measured real-time factor, and interpolates between the two samples around it,
// so the motion is smooth whatever the frame timing.

const DELAY_WALL_S = 0.06;  // how far behind the newest sample the view runs [s of wall time]

export class Playback {
  constructor() {
    this.latestTime = -Infinity;  // newest sample time of the main robot [s]
    this.arrivalWall = 0;         // performance.now() when it arrived [ms]
    this.rate = 1;                // simulated seconds per wall second (smoothed)
    this.shown = -Infinity;       // the time on screen [s]
    this.lastRateSample = null;   // {sim, wall} for the rate estimate
  }

  reset() {
    this.latestTime = -Infinity;
    this.shown = -Infinity;
    this.lastRateSample = null;
  }

  /** The main robot's newest sample time, at wall time `now` [ms]. */
  arrived(time, now) {
    if (time < this.latestTime) this.reset();  // the run was reset
    const p = this.lastRateSample;
    if (p && now - p.wall > 250) {
      const r = (time - p.sim) / ((now - p.wall) / 1000);
      if (Number.isFinite(r) && r >= 0) this.rate = 0.7 * this.rate + 0.3 * r;
      this.lastRateSample = { sim: time, wall: now };
    } else if (!p) {
      this.lastRateSample = { sim: time, wall: now };
    }
    this.latestTime = time;
    this.arrivalWall = now;
  }

  /** The time to show at wall time `now` [ms]: behind the newest sample, never going back. */
  timeAt(now) {
    if (!Number.isFinite(this.latestTime)) return this.latestTime;
    const lag = Math.max(this.rate, 0.05) * DELAY_WALL_S;
    const t = this.latestTime - lag + ((now - this.arrivalWall) / 1000) * this.rate;
    const floor = this.latestTime - 4 * lag - 0.05;  // far behind (a stall): catch up at once
    this.shown = Math.min(this.latestTime, Math.max(t, this.shown, floor));
    return this.shown;
  }
}

/**
 * Linear interpolation of the given columns of `samples` (a RobotSamples) at `time`;
 * null when the robot has no rows. Times outside the held rows clamp to the first or last.
 */
export function interpolate(samples, timeColumn, time, columns) {
  const n = samples.length;
  if (!n) return null;
  let i = samples.lowerBound(timeColumn, time);
  if (i <= 0) return columns.map((c) => samples.value(0, c));
  if (i >= n) return columns.map((c) => samples.value(n - 1, c));
  const t0 = samples.value(i - 1, timeColumn), t1 = samples.value(i, timeColumn);
  const w = t1 > t0 ? (time - t0) / (t1 - t0) : 1;
  return columns.map((c) => {
    const a = samples.value(i - 1, c);
    return a + w * (samples.value(i, c) - a);
  });
}
