// Foxglove's own client against handd-web: lists the advertised channels, then decodes N frames
// of /handd/frame with protobufjs from the advertised FileDescriptorSet alone, one JSON line
// each on stdout. Usage: node foxglove_frames.js ws://127.0.0.1:PORT/ N
'use strict';
const { FoxgloveClient } = require('@foxglove/ws-protocol');
const WebSocket = require('ws');
const protobuf = require('protobufjs');
const descriptor = require('protobufjs/ext/descriptor');

const [url, countText] = process.argv.slice(2);
const count = Number(countText);
const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
const timer = setTimeout(() => { console.error('timed out'); process.exit(2); }, 30000);
let frameType = null, subscription = null, seen = 0;

client.on('error', (e) => { console.error('error', e); process.exit(3); });
client.on('advertise', (channels) => {
  console.log(JSON.stringify({ channels: channels.map((c) => ({
    id: c.id, topic: c.topic, encoding: c.encoding, schemaName: c.schemaName })) }));
  const frame = channels.find((c) => c.topic === '/handd/frame');
  const set = descriptor.FileDescriptorSet.decode(Buffer.from(frame.schema, 'base64'));
  frameType = protobuf.Root.fromDescriptor(set).lookupType(frame.schemaName);
  subscription = client.subscribe(frame.id);
});
client.on('message', ({ subscriptionId, timestamp, data }) => {
  if (subscriptionId !== subscription) return;
  const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  const f = frameType.toObject(frameType.decode(bytes), { longs: String, enums: Number, defaults: true });
  const hand = (f.hands && f.hands.length) ? f.hands[0] : f;
  console.log(JSON.stringify({
    seq: f.seq, tick: f.tick, timeS: f.time_s, timestamp: String(timestamp),
    tickWallNs: f.tick_wall_ns,
    sensors: (hand.sensors || []).map((s) => ({
      index: s.index || 0, state: s.state || 0, mu: s.mu === undefined ? 0 : s.mu,
      displayed: s.displayed_centre || null })),
    objects: (f.objects || []).map((o) => ({ id: o.id || 0, position: o.world_from_object.position })),
  }));
  if (++seen >= count) { clearTimeout(timer); client.close(); process.exit(0); }
});
