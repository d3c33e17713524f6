// A hand-made WebSocket client on a raw TCP socket, for what a well-behaved library will not send: malformed
// frames, and a client that stops reading. Parses the server's (unmasked) frames.
import net from "node:net";
import crypto from "node:crypto";

export function rawConnect(port, { protocol = "foxglove.websocket.v1", host = "127.0.0.1" } = {}) {
  return new Promise((resolve, reject) => {
    const socket = net.connect(port, host);
    const key = crypto.randomBytes(16).toString("base64");
    let buffer = Buffer.alloc(0);
    let upgraded = false;
    const conn = { socket, frames: [], closed: false, bytes: 0, onFrame: null };
    socket.on("error", () => (conn.closed = true));
    socket.on("close", () => {
      conn.closed = true;
      if (!upgraded) reject(new Error("closed during the handshake"));
    });
    socket.on("data", (chunk) => {
      conn.bytes += chunk.length;
      buffer = Buffer.concat([buffer, chunk]);
      if (!upgraded) {
        const end = buffer.indexOf("\r\n\r\n");
        if (end < 0) return;
        const head = buffer.subarray(0, end).toString();
        buffer = buffer.subarray(end + 4);
        if (!head.startsWith("HTTP/1.1 101")) return reject(new Error(`handshake refused: ${head.split("\r\n")[0]}`));
        upgraded = true;
        resolve(conn);
      }
      buffer = parseFrames(buffer, conn);
    });
    socket.write(
      `GET / HTTP/1.1\r\nHost: ${host}:${port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
        `Sec-WebSocket-Key: ${key}\r\nSec-WebSocket-Version: 13\r\n` +
        (protocol ? `Sec-WebSocket-Protocol: ${protocol}\r\n` : "") + "\r\n");
  });
}

function parseFrames(buffer, conn) {
  for (;;) {
    if (buffer.length < 2) return buffer;
    const opcode = buffer[0] & 0x0f;
    let len = buffer[1] & 0x7f;
    let at = 2;
    if (len === 126) { if (buffer.length < 4) return buffer; len = buffer.readUInt16BE(2); at = 4; }
    else if (len === 127) { if (buffer.length < 10) return buffer; len = Number(buffer.readBigUInt64BE(2)); at = 10; }
    if (buffer.length < at + len) return buffer;
    const payload = buffer.subarray(at, at + len);
    const frame = { opcode, payload };
    conn.frames.push(frame);
    if (conn.frames.length > 5000) conn.frames.shift();
    conn.onFrame?.(frame);
    buffer = buffer.subarray(at + len);
  }
}

// A client frame (masked, as RFC 6455 requires, unless mask = false to break that rule).
export function clientFrame(opcode, payload, { mask = true, fin = true, rsv = 0 } = {}) {
  const data = Buffer.from(payload);
  const header = [((fin ? 0x80 : 0) | (rsv << 4) | opcode), (mask ? 0x80 : 0)];
  if (data.length < 126) header[1] |= data.length;
  else { header[1] |= 126; header.push(data.length >> 8, data.length & 0xff); }
  if (!mask) return Buffer.concat([Buffer.from(header), data]);
  const m = crypto.randomBytes(4);
  const masked = Buffer.from(data.map((b, i) => b ^ m[i % 4]));
  return Buffer.concat([Buffer.from(header), m, masked]);
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export async function until(predicate, timeout_ms, step_ms = 50) {
  const end = Date.now() + timeout_ms;
  while (Date.now() < end) {
    if (predicate()) return true;
    await sleep(step_ms);
  }
  return predicate();
}

export function textFrames(conn) {
  return conn.frames.filter((f) => f.opcode === 1).map((f) => JSON.parse(f.payload.toString()));
}
