// Run inside a network namespace whose loopback is rate-limited (test_web_slow_link.cpp sets it
// up): handd, handd-web on 127.0.0.1, and two viewers there, one subscribed as the page is
// (maxRateHz 60, acked), one as a Foxglove viewer (every frame, no ack). Prints one JSON line:
// each viewer's frame age at receipt (p50, p90, ms) and frames received, over `seconds` after
// a warm-up. Usage: node slow_link.js HANDD HANDD_WEB SECONDS
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');
const WebSocket = require('ws');

const [handdBin, webBin, secondsText] = process.argv.slice(2);
const tmp = fs.mkdtempSync('/tmp/handd-web-slow-');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const nowNs = () => (performance.timeOrigin + performance.now()) * 1e6;
const pct = (a, q) => { if (!a.length) return -1; const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };

function viewer(port, acked, maxRateHz) {
  const v = { ages: [], recording: false };
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, ['foxglove.websocket.v1']);
  ws.on('message', (d, binary) => {
    if (!binary) {
      const m = JSON.parse(d);
      if (m.op === 'advertise') {
        const sub = { id: 1, channelId: m.channels.find((c) => c.topic === '/handd/frame').id };
        if (maxRateHz) sub.maxRateHz = maxRateHz;
        if (acked) sub.acked = true;
        ws.send(JSON.stringify({ op: 'subscribe', subscriptions: [sub] }));
      }
      return;
    }
    const ts = d.readUInt32LE(5) + d.readUInt32LE(9) * 4294967296;
    if (v.recording) v.ages.push((nowNs() - ts) / 1e6);
    if (acked) ws.send('{"op":"ack","subscriptionId":1}');
  });
  v.ws = ws;
  return v;
}

(async () => {
  const sock = path.join(tmp, 'handd.sock');
  const handd = spawn(handdBin, ['--glove', 'sim:roll-sphere', '--tracker', 'sim:roll-sphere',
    '--listen', `unix:${sock}`], { stdio: 'ignore' });
  const web = spawn(webBin, ['--connect', `unix:${sock}`, '--listen', '127.0.0.1:0'],
    { stdio: ['ignore', 'pipe', 'ignore'] });
  const port = await new Promise((resolve) => web.stdout.on('data', (d) => {
    const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(d.toString()); if (m) resolve(Number(m[1]));
  }));
  const page = viewer(port, true, 60), foxglove = viewer(port, false, 0);
  // Warm up until both have frames (handd starting, the advertise's ~100 kB over the link).
  for (const v of [page, foxglove]) v.recording = true;
  for (let i = 0; i < 300 && (page.ages.length < 5 || foxglove.ages.length < 5); ++i) await sleep(100);
  await sleep(1000);
  for (const v of [page, foxglove]) v.ages = [];
  await sleep(Number(secondsText) * 1000);
  const out = {};
  for (const [name, v] of [['page', page], ['foxglove', foxglove]])
    out[name] = { p50_ms: pct(v.ages, 0.5), p90_ms: pct(v.ages, 0.9), p99_ms: pct(v.ages, 0.99), frames: v.ages.length };
  console.log(JSON.stringify(out));
  page.ws.terminate(); foxglove.ws.terminate();
  web.kill('SIGTERM'); handd.kill('SIGTERM');
  await sleep(300);
  fs.rmSync(tmp, { recursive: true, force: true });
  process.exit(0);
})();
