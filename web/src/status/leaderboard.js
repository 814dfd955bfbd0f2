// The class challenge's leaderboard (GET /api/v1/challenge, polled): the title, then one row per
// session, best first (rank, name, tool-error RMS and peak in µm, fault). Shown on the teacher's
// view and on every student's dashboard; hidden while there is no challenge.
const POLL_MS = 2000;

/**
 * @param {HTMLElement} box shown once there is a challenge  @param {HTMLElement} title
 * @param {HTMLElement} rows a <tbody>  @param {string} [mine] the page's own session id (its row is marked)
 */
export function showLeaderboard(box, title, rows, mine) {
  const cell = (text) => {
    const td = document.createElement("td");
    td.textContent = text;
    return td;
  };
  const um = (mm) => (typeof mm === "number" ? (1e3 * mm).toFixed(1) : "–");
  async function poll() {
    try {
      const r = await fetch("/api/v1/challenge");
      const c = await r.json();
      box.hidden = c.state === "none";
      const name = c.scenario?.title || c.scenario?.name || "challenge";
      title.textContent = c.state === "running" ? `${name}: scoring ${c.scored} of ${c.contestants}…` : name;
      rows.replaceChildren(...c.results.map((x) => {
        const tr = document.createElement("tr");
        if (x.session === mine) tr.dataset.mine = "";
        tr.append(cell(String(x.rank)), cell(x.name), cell(um(x.score.tool_error_rms_mm)),
          cell(um(x.score.tool_error_max_mm)), cell(x.score.fault?.text ?? ""));
        return tr;
      }));
    } catch {
      // the server is away: the next poll tries again
    }
    setTimeout(poll, POLL_MS);
  }
  poll();
}
