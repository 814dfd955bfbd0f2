// REST calls to /api/v1 (a student session's: /api/v1/sessions/{id}) with the bearer token when the
// page has one (?token=…); the server-wide routes (the library) through server(). Every answer is
// { ok, status, body } where a refusal's body is the server's {"error": {code, message, field}}.

export class ApiClient {
  /**
   * @param {string} origin e.g. http://127.0.0.1:8080  @param {string} [token]
   * @param {string} [session] a student session's id: its routes instead of the main session's
   */
  constructor(origin, token, session) {
    this.root = `${origin}/api/v1`;
    this.base = session ? `${this.root}/sessions/${encodeURIComponent(session)}` : this.root;
    this.session = session ?? "main";  // the page's session id, as the server's routes name it
    this.token = token;
  }

  /** A call of a route below /api/v1 that is not the session's (the library). */
  server(method, path, body) { return this.call(method, path, body, this.root); }

  async call(method, path, body, base = this.base) {
    // Every write says application/json, with or without a body: the server refuses writes without it.
    const headers = method === "GET" ? {} : { "content-type": "application/json" };
    if (this.token) headers.authorization = `Bearer ${this.token}`;
    const init = { method, headers };
    if (body !== undefined) init.body = JSON.stringify(body);
    let res;
    try {
      res = await fetch(base + path, init);
    } catch (e) {
      return {
        ok: false,
        status: 0,
        body: { error: { code: "network", message: `no answer from the server (${e.message})`, field: "" } }
      };
    }
    const text = await res.text();
    let parsed = text;
    try {
      parsed = JSON.parse(text);
    } catch {
      // CSV, Prometheus text: kept as a string
    }
    return { ok: res.ok, status: res.status, body: parsed };
  }

  get(path) { return this.call("GET", path); }
  put(path, body) { return this.call("PUT", path, body); }
  patch(path, body) { return this.call("PATCH", path, body); }
  post(path, body) { return this.call("POST", path, body ?? {}); }
  delete(path) { return this.call("DELETE", path); }
}

/** "message (field: x)" of a refusal, verbatim from the server. */
export function errorText(reply) {
  const e = reply.body?.error;
  if (!e) return `HTTP ${reply.status}: ${typeof reply.body === "string" ? reply.body : JSON.stringify(reply.body)}`;
  return `${reply.status} ${e.code}: ${e.message}${e.field ? ` (field: ${e.field})` : ""}`;
}
