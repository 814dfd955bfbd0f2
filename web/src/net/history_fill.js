// Fills the plots of a page from the server's history (GET /history?window=, docs/protocol.md
// "History") so that they start before the page connected: for each robot the seconds its rows
// lack, up to the first row the store holds of it (`until`: the stream's first step), at the
// stream's decimation; the store keeps the rows before that one. The server published that step
// before the frame that brought it, so the history holds every step up to it: history and stream
// meet without a gap and without a step twice, however long the request takes.
import { historyRows } from "../model/history_rows.js";

/**
 * Fetches each robot's history and hands it to `add(id, rows, count)`, robot by robot.
 * @param {import("./api_client.js").ApiClient} api
 * @param {number[]} robots  @param {number} decimation the stream's  @param {object} layout from sampleLayout()
 * @param {(id: number) => ({seconds: number, until: number|null}|null)} spanOf what a robot lacks: the
 *   seconds up to step `until` (null: up to the newest), or null when it lacks nothing
 * @param {(id, rows, count) => void} add
 * @returns {Promise<number>} rows fetched over all robots
 */
export async function fillFromHistory(api, robots, decimation, layout, spanOf, add) {
  let total = 0;
  await Promise.all(robots.map(async (id) => {
    const span = spanOf(id);
    if (!span) return;
    const until = span.until === null ? "" : `&until=${span.until}`;
    const r = await api.get(`/history?window=${span.seconds}&decimation=${decimation}&robot=${id}${until}`);
    if (!r.ok) return;  // a ghost removed meanwhile (404), an old server: the plots start live
    const { rows, count } = historyRows(r.body, layout);
    add(id, rows, count);
    total += count;
  }));
  return total;
}
