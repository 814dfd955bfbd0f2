// Which session the page shows and with what token: ?session=ID&token=T or the teacher's ?token=T
// (the link the server or the join page gave), remembered in the browser's storage per session (the
// main one's as "main") and dropped from the address bar, so that a reload returns to the same robot
// with its rights.

/**
 * @param {URLSearchParams} params the page's query  @param {Storage} storage e.g. localStorage
 * @returns {{session: (string|undefined), token: (string|undefined)}}
 */
export function pageSession(params, storage) {
  const session = params.get("session") || undefined;
  let token = params.get("token") || undefined;
  const key = `psplab.token.${session ?? "main"}`;
  try {
    if (token) storage.setItem(key, token);
    else token = storage.getItem(key) || undefined;
  } catch {
    // storage blocked (private mode): the address's token only
  }
  return { session, token };
}

/** Takes ?token= out of the address bar once pageSession kept it: a projected or copied address shows no token. */
export function dropTokenFromAddress() {
  const url = new URL(location.href);
  if (!url.searchParams.has("token")) return;
  url.searchParams.delete("token");
  history.replaceState(history.state, "", url);
}

/** Shows whose robot a student session's page draws ("Ada's robot"), from GET /sessions/{id}. */
export async function showOwner(api, session, element) {
  if (!session) return;
  const r = await api.get("");
  if (!r.ok) return;
  element.textContent = `${r.body.name}'s robot`;
  element.title = `session ${r.body.id} on this server`;
  element.hidden = false;
}
