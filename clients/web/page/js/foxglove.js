// A foxglove.websocket.v1 client for the page: advertise, subscribe by topic, Message Data.

export class FoxgloveClient {
  // onMessage(topic, Uint8Array payload, timestamp_ns); onState(text, ok); onDaemon(up, text):
  // the gateway's word on its link to handd (its "handd-link" status while handd is down).
  constructor(url, subscriptions, onMessage, onState, onDaemon = () => {}) {
    this.url = url;
    this.wanted = subscriptions; // [{topic, maxRateHz}]
    this.onMessage = onMessage;
    this.onState = onState;
    this.onDaemon = onDaemon;
    this.topics = new Map(); // subscription id -> topic
    this.acked = new Set();  // subscriptions whose every message this client acknowledges
    this.connect();
  }

  connect() {
    const ws = new WebSocket(this.url, ['foxglove.websocket.v1']);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => { this.topics.clear(); this.acked.clear(); this.onState('connected', true); };
    ws.onclose = () => {
      this.onState('reconnecting', false);
      // A gateway with a viewer token refuses an expired session's upgrade (401), which a
      // WebSocket cannot tell: the page asks, and reloads into the sign-in form.
      fetch('/', { method: 'HEAD', cache: 'no-store' })
        .then((r) => { if (r.status === 401) location.reload(); })
        .catch(() => {});
      setTimeout(() => this.connect(), 1000);
    };
    ws.onmessage = (e) => {
      if (typeof e.data === 'string') return this.onText(JSON.parse(e.data));
      const bytes = new Uint8Array(e.data);
      if (bytes.length < 13 || bytes[0] !== 0x01) return;
      const view = new DataView(e.data);
      const id = view.getUint32(1, true);
      const topic = this.topics.get(id);
      if (topic === undefined) return;
      // Taken: the gateway may write the next one, which is then the newest it has.
      if (this.acked.has(id)) ws.send(JSON.stringify({ op: 'ack', subscriptionId: id }));
      const ts = view.getUint32(5, true) + view.getUint32(9, true) * 4294967296;
      this.onMessage(topic, bytes.subarray(13), ts);
    };
  }

  onText(msg) {
    if (msg.op === 'advertise') {
      const subs = [];
      for (const ch of msg.channels) {
        const want = this.wanted.find((w) => w.topic === ch.topic);
        if (!want) continue;
        const id = subs.length + 1;
        this.topics.set(id, ch.topic);
        const sub = { id, channelId: ch.id };
        if (want.maxRateHz) sub.maxRateHz = want.maxRateHz;
        if (want.acked) { sub.acked = true; this.acked.add(id); }
        subs.push(sub);
      }
      this.ws.send(JSON.stringify({ op: 'subscribe', subscriptions: subs }));
    } else if (msg.op === 'status' && msg.id === 'handd-link') {
      this.onDaemon(msg.level === 0, msg.message);
    } else if (msg.op === 'removeStatus' && (msg.statusIds || []).includes('handd-link')) {
      this.onDaemon(true, '');
    } else if (msg.op === 'status' && msg.level > 0) {
      console.warn('handd-web:', msg.message);
    }
  }
}
