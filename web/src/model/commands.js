// Decoded server messages → typed commands, the one vocabulary the rest of the page acts on
// (as MeshCat's viewer turns its messages into scene commands). Nothing here touches the DOM.
import { sampleLayout } from "./fields.js";

/**
 * @typedef {{kind: "configure", hello: object, layout: object, restarted: boolean}} Configure
 * @typedef {{kind: "samples", robot: number, rows: Float64Array, count: number}} Samples
 * @typedef {{kind: "event", event: {seq, kind, step, time, description, data}}} EventCommand
 * @typedef {{kind: "access", authorized: boolean, reason: string}} Access
 * @typedef {{kind: "reply", message: object}} ReplyCommand
 */

/** The typed commands one message stands for (possibly none). */
export function toCommands(m) {
  switch (m.type) {
    case "hello":
      return [{ kind: "configure", hello: m, layout: sampleLayout(m.sample_fields), restarted: !!m.restarted }];
    case "state":
      return m.robots.map((r) => ({ kind: "samples", robot: r.robot, rows: r.rows, count: r.count }));
    case "event":
      return [{ kind: "event", event: m.event }];
    case "auth":
      return [{
        kind: "access",
        authorized: m.authorized === true,
        reason: m.error ? `the server refused the page's token: ${m.error.message}` :
          m.authorized ? "" :
                         "the token does not allow changes",
      }];
    default:
      return [];
  }
}

/** Event kinds drawn as markers on the plots' time axis, by marker class. */
export const MARKED_EVENTS = {
  change_applied: "change",
  disturbance_started: "disturbance",
  rule_added: "rule",
  fault: "fault",
};
