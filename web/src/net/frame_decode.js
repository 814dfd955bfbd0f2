// Decoding of the server's WebSocket messages (docs/protocol.md): binary state frames
// ("PSF1": u32 robot count, f64 seq, then per robot u32 id, u32 row count, rows × fields f64,
// little-endian), JSON state frames, and the JSON text messages (hello, event, reply, …).

const MAGIC = 0x31465350;  // "PSF1" read as a little-endian u32

/**
 * A state frame: { type: "state", seq, robots: [{ robot, count, rows: Float64Array (count × rowSize) }] }.
 * Binary rows are views into `buffer` (no copy); throws on a malformed frame.
 * @param {ArrayBuffer} buffer  the message (8-byte aligned at offset 0, as WebSocket buffers are)
 * @param {number} rowSize      numbers per row (hello.sample_fields.length)
 */
export function decodeBinaryFrame(buffer, rowSize) {
  const view = new DataView(buffer);
  if (buffer.byteLength < 16 || view.getUint32(0, true) !== MAGIC) throw new Error("not a PSF1 state frame");
  const count = view.getUint32(4, true);
  const seq = view.getFloat64(8, true);
  const robots = [];
  let offset = 16;
  for (let r = 0; r < count; r++) {
    if (offset + 8 > buffer.byteLength) throw new Error("state frame truncated in a robot header");
    const robot = view.getUint32(offset, true);
    const rows = view.getUint32(offset + 4, true);
    offset += 8;
    const bytes = rows * rowSize * 8;
    if (offset + bytes > buffer.byteLength) throw new Error("state frame truncated in its rows");
    robots.push({ robot, count: rows, rows: new Float64Array(buffer, offset, rows * rowSize) });
    offset += bytes;
  }
  return { type: "state", seq, robots };
}

/** A JSON state frame {"type":"state","seq","robots":[{"robot","rows":[[…]]}]} in the binary frame's shape. */
function fromJsonFrame(m, rowSize) {
  return {
    type: "state",
    seq: m.seq,
    robots: m.robots.map((r) => {
      const rows = new Float64Array(r.rows.length * rowSize);
      r.rows.forEach((row, i) => rows.set(row, i * rowSize));
      return { robot: r.robot, count: r.rows.length, rows };
    }),
  };
}

/**
 * One WebSocket message → a plain object with a `type` ("hello", "state", "event", "reply", "error", …).
 * @param {string|ArrayBuffer} data
 * @param {number} rowSize  numbers per state row, known once the hello has arrived (0 before)
 */
export function decodeMessage(data, rowSize) {
  if (typeof data !== "string") return decodeBinaryFrame(data, rowSize);
  const m = JSON.parse(data);
  return m.type === "state" ? fromJsonFrame(m, rowSize) : m;
}
