// One moment of the session's past as the page draws it: every robot's rows of the shown seconds up
// to that step, from GET /history?window=&until= (docs/protocol.md, "History"), in a SampleStore of
// its own, which the 3D view and the plots draw instead of the live one while the timeline is
// scrubbed back. The live store keeps filling meanwhile: the robot runs on.
import { historyRows } from "../model/history_rows.js";
import { SampleStore } from "../model/sample_store.js";

/**
 * @param {import("../net/api_client.js").ApiClient} api  @param {number[]} robots
 * @param {number} step the moment  @param {number} seconds how much before it  @param {number} decimation
 * @param {object} layout the hello's (sampleLayout())  @param {number} period the control period [s]
 * @returns {Promise<SampleStore>} rows up to and with `step` (or the history's last row before it)
 */
export async function pastMoment(api, robots, step, seconds, decimation, layout, period) {
  const store = new SampleStore(layout, Math.ceil(seconds / (period * decimation)) + 16);
  await Promise.all(robots.map(async (id) => {
    const r = await api.get(`/history?window=${seconds}&until=${step + 1}&decimation=${decimation}&robot=${id}`);
    if (!r.ok) return;  // a robot that did not exist then (a ghost added later): not drawn
    const { rows, count } = historyRows(r.body, layout);
    if (count) store.add(id, rows, count);
  }));
  return store;
}
