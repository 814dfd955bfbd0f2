// Fills the plots of a page from the server's history (GET /history?window=, docs/protocol.md) so
// that they start before the page connected: the rows of the last `seconds` of each robot at the
// stream's decimation, of which the store keeps those older than the rows it holds. Asked for once
// the first live frame is in, the history reaches at least that frame's first step (it is read
// after the frame was built): history and stream meet without a gap and without a step twice.
import { historyRows } from "../model/history_rows.js";

/**
 * Fetches each robot's history and hands it to `add(id, rows, count)`, robot by robot.
 * @param {import("./api_client.js").ApiClient} api
 * @param {number[]} robots  @param {number} seconds window  @param {number} decimation the stream's
 * @param {object} layout from sampleLayout()  @param {(id, rows, count) => void} add
 * @returns {Promise<number>} rows fetched over all robots
 */
export async function fillFromHistory(api, robots, seconds, decimation, layout, add) {
  let total = 0;
  await Promise.all(robots.map(async (id) => {
    const r = await api.get(`/history?window=${seconds}&decimation=${decimation}&robot=${id}`);
    if (!r.ok) return;  // a ghost removed meanwhile (404), an old server: the plots start live
    const { rows, count } = historyRows(r.body, layout);
    add(id, rows, count);
    total += count;
  }));
  return total;
}
