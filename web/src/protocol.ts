// A minimal browser client of the Foxglove WebSocket protocol v1 (subprotocol foxglove.websocket.v1), JSON encoding:
// reads serverInfo and advertise, subscribes to every channel, decodes messageData (opcode 0x01) and time (0x02).
export interface Channel {
  id: number;
  topic: string;
  encoding: string;
  schemaName: string;
  schema: string;
}

export interface ServerInfo {
  name: string;
  capabilities: string[];
  metadata?: Record<string, string>;
}

export interface Handlers {
  onServerInfo(info: ServerInfo): void;
  onMessage(topic: string, stampNs: bigint, payload: unknown): void;
  onTime(stampNs: bigint): void;
  onStatus(level: number, message: string): void;
  onOpen(): void;
  onClose(reason: string): void;
}

export class FoxgloveConnection {
  private ws: WebSocket;
  private topicOfSubscription = new Map<number, string>();
  private nextSubscriptionId = 1;
  private decoder = new TextDecoder();

  constructor(url: string, private handlers: Handlers) {
    this.ws = new WebSocket(url, ["foxglove.websocket.v1"]);
    this.ws.binaryType = "arraybuffer";
    this.ws.onopen = () => handlers.onOpen();
    this.ws.onclose = (e) => handlers.onClose(e.reason || `code ${e.code}`);
    this.ws.onmessage = (e) => this.receive(e.data);
  }

  close(): void {
    this.ws.close();
  }

  private receive(data: string | ArrayBuffer): void {
    if (typeof data === "string") {
      this.receiveText(JSON.parse(data));
      return;
    }
    const view = new DataView(data);
    const op = view.getUint8(0);
    if (op === 0x01) {
      const topic = this.topicOfSubscription.get(view.getUint32(1, true));
      if (topic === undefined) return;
      const stamp = view.getBigUint64(5, true);
      const payload = JSON.parse(this.decoder.decode(new Uint8Array(data, 13)));
      this.handlers.onMessage(topic, stamp, payload);
    } else if (op === 0x02) {
      this.handlers.onTime(view.getBigUint64(1, true));
    }
  }

  private receiveText(msg: { op: string; [k: string]: unknown }): void {
    if (msg.op === "serverInfo") {
      this.handlers.onServerInfo(msg as unknown as ServerInfo);
    } else if (msg.op === "advertise") {
      const subscriptions = (msg.channels as Channel[])
        .filter((c) => c.encoding === "json")
        .map((c) => {
          const id = this.nextSubscriptionId++;
          this.topicOfSubscription.set(id, c.topic);
          return { id, channelId: c.id };
        });
      this.ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
    } else if (msg.op === "status") {
      this.handlers.onStatus(msg.level as number, msg.message as string);
    }
  }
}
