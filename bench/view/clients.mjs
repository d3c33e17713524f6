// N Foxglove clients (@foxglove/ws-protocol) subscribed to every channel for SECONDS; prints the messages received.
// Usage: node clients.mjs PORT N SECONDS
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = wsProtocol;
const [port, n, seconds] = process.argv.slice(2).map(Number);
let messages = 0;
const clients = [];
for (let i = 0; i < n; ++i) {
  const c = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  c.on("advertise", (list) => list.forEach((ch) => c.subscribe(ch.id)));
  c.on("message", () => messages++);
  clients.push(c);
}
setTimeout(() => {
  console.log(JSON.stringify({ clients: n, messages, per_client_per_s: messages / n / seconds }));
  clients.forEach((c) => c.close());
  process.exit(0);
}, seconds * 1000);
