// "Branch here": a new session from a past step of this one (POST /api/v1/sessions {"name", "from":
// {"session", "at_step"}}, docs/protocol.md "Branching"), paused at that step with the state it had
// there, opened in a second dashboard beside this one. Its token is kept as the join page keeps one.
import { errorText } from "../net/api_client.js";

/**
 * @param {import("../net/api_client.js").ApiClient} root the server's /api/v1 (not a session's)
 * @param {string} session the session to branch ("main" or a student's id)  @param {number} step
 * @param {string} name the new session's name (≤ 60 characters)  @param {Window|null} tab a tab opened
 *   at the click (a popup opened after the request would be blocked), sent to the branch's dashboard
 * @returns {Promise<{ok: boolean, text: string, url?: string}>}
 */
export async function branchAt(root, session, step, name, tab) {
  const r = await root.post("/sessions", { name, from: { session, at_step: step } });
  if (!r.ok) {
    tab?.close();
    return { ok: false, text: `branch at step ${step}: ${errorText(r)}` };
  }
  try {
    window.localStorage.setItem(`psplab.token.${r.body.id}`, r.body.token);
  } catch {
    // storage blocked: the address carries the token
  }
  const url = new URL(r.body.url, location.origin).href;
  if (tab) tab.location.href = url;
  return { ok: true, text: `branch "${r.body.name}" made at step ${step}, paused there: ${url}`, url };
}
