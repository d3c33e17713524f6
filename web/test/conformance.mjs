// Protocol conformance with a client that bikesim did not write: @foxglove/ws-protocol's FoxgloveClient (over `ws`)
// subscribes to every advertised channel for a few seconds and checks each message against its channel's schema.
// Usage: node conformance.mjs ws://127.0.0.1:8765 [seconds] [--expect-channels N]
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { checkSchema } from "./schema_check.mjs";

const { FoxgloveClient } = wsProtocol;

const url = process.argv[2];
const seconds = Number(process.argv[3] ?? 3);
const expectIndex = process.argv.indexOf("--expect-channels");
const expectChannels = expectIndex > 0 ? Number(process.argv[expectIndex + 1]) : 3;
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const decoder = new TextDecoder();
const channels = new Map(); // subscription id -> {topic, schema, count, problems}
let serverInfo;
let timeMessages = 0;
const statuses = [];

client.on("serverInfo", (info) => (serverInfo = info));
client.on("status", (s) => statuses.push(s));
client.on("time", () => timeMessages++);
client.on("error", (e) => { console.error(`FAIL - client error: ${e}`); process.exit(1); });
client.on("advertise", (list) => {
  for (const ch of list) {
    const id = client.subscribe(ch.id);
    channels.set(id, { topic: ch.topic, encoding: ch.encoding, schemaEncoding: ch.schemaEncoding,
      schema: JSON.parse(ch.schema), count: 0, stampMismatch: 0, problems: [] });
  }
});
client.on("message", ({ subscriptionId, timestamp, data }) => {
  const ch = channels.get(subscriptionId);
  const payload = JSON.parse(decoder.decode(data));
  ch.count++;
  if (ch.problems.length < 5) ch.problems.push(...checkSchema(ch.schema, payload));
  // messageData carries the sample's own timestamp (pose and cycle: the source cycle's stamp_ns).
  if ("stamp_ns" in payload && ch.topic !== "bikesim/status" && BigInt(Math.round(payload.stamp_ns)) !== timestamp) {
    // stamp_ns above 2^53 is not exact as a JS number: compare within 1 us
    if (Math.abs(Number(timestamp) - payload.stamp_ns) > 1000) ch.stampMismatch++;
  }
});

setTimeout(() => {
  let failures = 0;
  const check = (what, ok) => { console.log(`${ok ? "ok  " : "FAIL"} - ${what}`); if (!ok) failures++; };
  check("serverInfo received, capabilities include time", serverInfo?.capabilities?.includes("time"));
  check(`${expectChannels} channels advertised`, channels.size === expectChannels);
  for (const ch of channels.values()) {
    check(`${ch.topic}: encoding json, schemaEncoding jsonschema`, ch.encoding === "json" && ch.schemaEncoding === "jsonschema");
    check(`${ch.topic}: ${ch.count} messages received`, ch.count > 0);
    check(`${ch.topic}: every message matches the schema ${ch.problems.length ? ch.problems.join("; ") : ""}`, ch.problems.length === 0);
    check(`${ch.topic}: messageData timestamp = the sample's stamp_ns`, ch.stampMismatch === 0);
  }
  check(`${timeMessages} time messages`, timeMessages > 0);
  check(`no error status (${statuses.map((s) => s.message).join("; ")})`, !statuses.some((s) => s.level === 2));
  const counts = Object.fromEntries([...channels.values()].map((c) => [c.topic, c.count]));
  console.log(JSON.stringify({ counts, seconds }));
  client.close();
  process.exit(failures ? 1 : 0);
}, seconds * 1000);
