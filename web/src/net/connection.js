// The WebSocket link to `psplab serve`: connects, decodes, reconnects by itself with exponential
// back-off, and resumes the event stream by sequence number (?since=<last event seq>) so no event
// is lost across a drop. It only moves messages: what they mean is decided in model/commands.js.
import { decodeMessage } from "./frame_decode.js";

const BACKOFF_FIRST_MS = 500;
const BACKOFF_MAX_MS = 8000;

export class Connection {
  /**
   * @param {object} o
   * @param {string} o.url          ws://host:port/ws
   * @param {object} o.subscription { rate [Hz], decimation, format }
   * @param {string} [o.session]    a student session's id: the socket is ?session=… (none: the main one)
   * @param {string} [o.token]      sent in an auth message after the hello (never in the URL, so a
   *                                bad token cannot keep the stream from opening)
   * @param {(m: object) => void} o.onMessage  every decoded message
   * @param {(s: {state: string, detail: string}) => void} o.onStatus  connecting/live/reconnecting
   */
  constructor({ url, subscription, token, session, onMessage, onStatus }) {
    this.url = url;
    this.sessionId = session;  // a student session's id (?session=), or none for the main one
    this.subscription = subscription;
    this.token = token;
    this.onMessage = onMessage;
    this.onStatus = onStatus;
    this.rowSize = 0;         // numbers per state row, from the hello
    this.lastEventSeq = 0;    // the newest event received: resume point
    this.session = null;      // session id of the hello, to detect a restarted server
    this.attempt = 0;
    this.ws = null;
    this.pending = new Map(); // socket request id → resolve
    this.nextId = 1;
  }

  start() {
    const q = new URLSearchParams({
      rate: String(this.subscription.rate),
      decimation: String(this.subscription.decimation),
      format: this.subscription.format,
    });
    if (this.lastEventSeq > 0) q.set("since", String(this.lastEventSeq));
    if (this.sessionId) q.set("session", this.sessionId);
    this.onStatus({
      state: this.attempt ? "reconnecting" : "connecting",
      detail: this.attempt ? `attempt ${this.attempt + 1}` : ""
    });
    const ws = new WebSocket(`${this.url}?${q}`);
    ws.binaryType = "arraybuffer";
    this.ws = ws;
    ws.onmessage = (e) => this.receive(e.data);
    ws.onclose = () => this.closed();
    // onerror is always followed by onclose, where the retry is scheduled.
    ws.onerror = () => {};
  }

  receive(data) {
    let m;
    try {
      m = decodeMessage(data, this.rowSize);
    } catch (e) {
      console.warn("psplab: dropped an undecodable message:", e.message);
      return;
    }
    if (m.type === "hello") {
      this.rowSize = m.sample_fields.length;
      m.restarted = this.session !== null && m.session !== this.session;
      this.session = m.session;
      if (m.restarted) this.lastEventSeq = m.last_event_seq;  // a new session: its old seqs mean nothing
      this.attempt = 0;
      this.onStatus({ state: "live", detail: "" });
      if (this.token)
        this.request({ type: "auth", token: this.token }).then((r) => this.onMessage({...r, type: "auth" }));
    }
    if (m.type === "event") this.lastEventSeq = Math.max(this.lastEventSeq, m.event.seq);
    if (
      (m.type === "auth" || m.type === "subscribed" || m.type === "pong" || m.type === "error") &&
      this.pending.has(m.id)) {
      this.pending.get(m.id)(m);
      this.pending.delete(m.id);
      return;
    }
    this.onMessage(m);
  }

  /** A socket message with an id; resolves with the server's answer to it. */
  request(message) {
    const id = `c${this.nextId++}`;
    return new Promise((resolve) => {
      this.pending.set(id, resolve);
      this.ws.send(JSON.stringify({ ...message, id }));
    });
  }

  closed() {
    for (const resolve of this.pending.values()) resolve({ type: "error", error: { message: "connection closed" } });
    this.pending.clear();
    const delay = Math.min(BACKOFF_MAX_MS, BACKOFF_FIRST_MS * 2 ** this.attempt) * (0.8 + 0.4 * Math.random());
    this.attempt += 1;
    this.onStatus(
      { state: "reconnecting", detail: `retry in ${(delay / 1000).toFixed(1)} s (attempt ${this.attempt})` });
    setTimeout(() => this.start(), delay);
  }
}
