// Bad input to the bridge: malformed WebSocket frames, unknown ops, subscribe to a missing channel, bad JSON, binary
// client messages, no subprotocol, 100 connect/disconnect cycles, a client that reads slowly and one that never
// reads. Each gets protocol status messages or is closed; a well-behaved client keeps its samples throughout and
// the bridge stays up. Run with the bridge's --stall-timeout-s 3 and small TCP buffers (see bridge_e2e.sh).
// Usage: node bad_input.mjs PORT
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";
import { clientFrame, rawConnect, sleep, textFrames, until } from "./raw_ws.mjs";

const { FoxgloveClient } = wsProtocol;
const port = Number(process.argv[2]);
let failures = 0;
const check = (what, ok) => { console.log(`${ok ? "ok  " : "FAIL"} - ${what}`); if (!ok) failures++; };
const statusWith = (conn, level, text) => textFrames(conn).some((m) => m.op === "status" && m.level === level && m.message.includes(text));

async function opsGetStatus() {
  const c = await rawConnect(port);
  await until(() => textFrames(c).some((m) => m.op === "advertise"), 3000);
  const send = (text) => c.socket.write(clientFrame(1, text));
  send(JSON.stringify({ op: "fly" }));
  send("this is not json");
  send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 99 }] }));
  send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 2, channelId: 1 }, { id: 2, channelId: 2 }] }));
  send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [77] }));
  send(JSON.stringify({ op: "setParameters", parameters: [{ name: "speed", value: 9 }] }));
  c.socket.write(clientFrame(2, Buffer.from([1, 0, 0, 0, 0])));
  await until(() => textFrames(c).filter((m) => m.op === "status").length >= 7, 3000);
  check("unknown op -> error status", statusWith(c, 2, "unknown op 'fly'"));
  check("not JSON -> error status", statusWith(c, 2, "not a JSON text message"));
  check("subscribe to a missing channel -> error status", statusWith(c, 2, "no channel with id 99"));
  check("reused subscription id -> error status", statusWith(c, 2, "subscription id 2 is in use"));
  check("unsubscribe of an unknown id -> warning status", statusWith(c, 1, "no subscription with id 77"));
  check("setParameters (read-only bridge) -> error status", statusWith(c, 2, "read-only"));
  check("binary client message -> error status", statusWith(c, 2, "binary client messages"));
  check("that client is still served", !c.closed);
  c.socket.destroy();
}

async function malformedFramesClose() {
  const cases = [
    ["a reserved opcode 0x3", clientFrame(3, "x")],
    ["RSV bits without an extension", clientFrame(1, "{}", { rsv: 7 })],
    ["invalid UTF-8 in a text frame", clientFrame(1, Buffer.from([0xff, 0xfe, 0xfd]))],
    ["a continuation frame with nothing to continue", clientFrame(0, "x")],
    ["random bytes", Buffer.from(Array.from({ length: 64 }, (_, i) => (i * 37 + 11) & 0xff))],
  ];
  for (const [what, bytes] of cases) {
    const c = await rawConnect(port);
    c.socket.write(bytes);
    check(`${what}: the bridge closes that connection`, await until(() => c.closed, 5000));
    c.socket.destroy();
  }
  // libwebsockets takes an unmasked client frame (RFC 6455 5.1 says close): then its content is judged like any
  // other message, so garbage in it gets an error status.
  const u = await rawConnect(port);
  u.socket.write(clientFrame(1, "garbage, unmasked", { mask: false }));
  check("an unmasked client frame with garbage: error status or closed",
    await until(() => u.closed || statusWith(u, 2, "not a JSON text message"), 5000));
  u.socket.destroy();
  // Not even a WebSocket handshake: HTTP garbage gets an HTTP error or a close.
  const answer = await new Promise((resolve) => {
    import("node:net").then(({ default: net }) => {
      let got = "";
      const s = net.connect(port, "127.0.0.1", () => s.write("\x16\x03\x01 not http at all\r\n\r\n"));
      s.on("data", (d) => (got += d.toString("latin1")));
      s.on("close", () => resolve(got ? `answered ${got.split("\r\n")[0]}, closed` : "closed"));
      s.on("error", () => resolve("reset"));
      setTimeout(() => { s.destroy(); resolve(got ? `answered ${got.split("\r\n")[0]}` : "nothing in 10 s"); }, 10000);
    });
  });
  check(`a non-HTTP request: ${answer}`, answer !== "nothing in 10 s");
  const refused = await rawConnect(port, { protocol: null }).then(() => false, () => true);
  check("a WebSocket without the foxglove.websocket.v1 subprotocol is refused", refused);
}

async function connectCycles(n) {
  let opened = 0;
  for (let i = 0; i < n; ++i) {
    const ws = new WebSocket(`ws://127.0.0.1:${port}`, ["foxglove.websocket.v1"]);
    await new Promise((resolve) => {
      ws.once("message", () => {
        opened++;
        if (i % 2) ws.close(); else ws.terminate(); // half clean, half abrupt
        resolve();
      });
      ws.on("error", resolve);
      setTimeout(resolve, 3000);
    });
  }
  check(`${n} connect/disconnect cycles, every one got serverInfo (${opened})`, opened === n);
}

// A good client that counts its poses per second, and its bridge_dropped_messages.
function goodClient() {
  const client = new FoxgloveClient({ ws: new WebSocket(`ws://127.0.0.1:${port}`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const state = { poses: 0, perSecond: [], dropped: 0, topics: new Map() };
  client.on("advertise", (list) => { for (const ch of list) state.topics.set(client.subscribe(ch.id), ch.topic); });
  client.on("message", ({ subscriptionId, data }) => {
    const topic = state.topics.get(subscriptionId);
    if (topic === "bikesim/pose") state.poses++;
    if (topic === "bikesim/status") state.dropped = JSON.parse(new TextDecoder().decode(data)).bridge_dropped_messages;
  });
  const timer = setInterval(() => { state.perSecond.push(state.poses); state.poses = 0; }, 1000);
  state.close = () => { clearInterval(timer); client.close(); };
  return state;
}

async function slowAndStuckClients() {
  const good = goodClient();
  const subscribeAll = (c) => c.socket.write(clientFrame(1, JSON.stringify({ op: "subscribe",
    subscriptions: [1, 2, 3].map((id) => ({ id, channelId: id })) })));
  const slow = await rawConnect(port);
  const stuck = await rawConnect(port);
  await until(() => textFrames(slow).some((m) => m.op === "advertise") && textFrames(stuck).some((m) => m.op === "advertise"), 3000);
  subscribeAll(slow);
  subscribeAll(stuck);
  slow.socket.pause();
  stuck.socket.pause();
  await sleep(2500); // below the stall timeout (3 s): the slow client then reads again
  slow.socket.resume();
  await sleep(2500);
  slow.socket.pause();
  await sleep(2000);
  slow.socket.resume();
  await sleep(1500);
  const statusPayloads = slow.frames.filter((f) => f.opcode === 2 && f.payload[0] === 1 && f.payload.readUInt32LE(1) === 2)
    .map((f) => JSON.parse(f.payload.subarray(13).toString()));
  const maxDropped = Math.max(0, ...statusPayloads.map((s) => s.bridge_dropped_messages));
  check(`a slow client loses samples, counted in its bikesim/status (bridge_dropped_messages up to ${maxDropped})`, maxDropped > 0);
  check("... and told by a warning status", statusWith(slow, 1, "reads too slowly"));
  check("... and stays connected", !slow.closed);
  stuck.socket.resume(); // whatever the kernel still holds, then the close
  check("a client that never reads is closed by the bridge", await until(() => stuck.closed, 5000));
  const seconds = good.perSecond.slice(1);
  check(`the good client got poses every second meanwhile (${seconds.join(", ")} per s)`, seconds.length >= 6 && seconds.every((n) => n > 0));
  check(`the good client lost nothing (bridge_dropped_messages ${good.dropped})`, good.dropped === 0);
  good.close();
  slow.socket.destroy();
  stuck.socket.destroy();
}

async function clientLimit() {
  const clients = [];
  for (let i = 0; i < 8; ++i) clients.push(await rawConnect(port));
  const extra = await rawConnect(port);
  check("a client beyond --max-clients gets an error status and is closed",
    (await until(() => extra.closed, 5000)) && statusWith(extra, 2, "too many clients"));
  for (const c of clients) c.socket.destroy();
  extra.socket.destroy();
  await sleep(300);
}

await opsGetStatus();
await malformedFramesClose();
await connectCycles(100);
await clientLimit();
await slowAndStuckClients();
console.log(`${failures === 0 ? "PASS" : "FAIL"}: bad input (${failures} failed checks)`);
process.exit(failures ? 1 : 0);
