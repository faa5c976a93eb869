// make bench: handd-web in front of handd (sim:roll-sphere, 1 kHz) with 32 browser-like viewers
// (the page's subscription: /handd/frame at maxRateHz 60, acked) and 2 Foxglove-protocol
// subscribers wanting every frame (no rate, no ack); per run: frame age at receipt (the
// receiver's wall clock minus the frame's tick_wall_ns, the Message Data timestamp) p50/p99
// per group, messages/s, and the gateway's and the daemon's CPU (% of one core, /proc/PID/stat).
// Usage: node web_viewers.js BUILD_DIR [runs] [seconds] [json-out]
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');
const WebSocket = require(process.env.HANDD_WEB_NODE_MODULES + '/ws');

const [build, runsText = '3', secondsText = '10', jsonOut] = process.argv.slice(2);
const runs = Number(runsText), seconds = Number(secondsText);
const tmp = fs.mkdtempSync('/tmp/handd-web-bench-');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const nowNs = () => (performance.timeOrigin + performance.now()) * 1e6;
const cpuTicks = (pid) => {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return Number(f[11]) + Number(f[12]); // utime + stime, in clock ticks (100 Hz)
};
const pct = (a, q) => { if (!a.length) return NaN; const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
const median = (a) => pct(a, 0.5);

function viewer(port, group, acked, maxRateHz) {
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, ['foxglove.websocket.v1']);
  ws.binaryType = 'nodebuffer';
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
    if (d[0] !== 1) return;
    const ts = d.readUInt32LE(5) + d.readUInt32LE(9) * 4294967296;
    if (group.recording) { group.ages.push((nowNs() - ts) / 1e6); group.count += 1; }
    if (acked) ws.send('{"op":"ack","subscriptionId":1}');
  });
  return ws;
}

(async () => {
  const sock = path.join(tmp, 'handd.sock');
  const handd = spawn(`${build}/daemon/handd`, ['--glove', 'sim:roll-sphere', '--tracker', 'sim:roll-sphere',
    '--listen', `unix:${sock}`, '--listen', 'tcp://127.0.0.1:0'], { stdio: 'ignore' });
  await sleep(1500);
  const web = spawn(`${build}/clients/web/handd-web`, ['--connect', `unix:${sock}`, '--listen', '127.0.0.1:0'],
    { stdio: ['ignore', 'pipe', 'ignore'] });
  const port = await new Promise((resolve) => web.stdout.on('data', (d) => {
    const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(d.toString()); if (m) resolve(Number(m[1]));
  }));
  const browsers = { ages: [], count: 0, recording: false };
  const foxglove = { ages: [], count: 0, recording: false };
  const sockets = [];
  for (let i = 0; i < 32; ++i) sockets.push(viewer(port, browsers, true, 60));
  for (let i = 0; i < 2; ++i) sockets.push(viewer(port, foxglove, false, 0));
  await sleep(2000);
  const results = [];
  for (let r = 0; r < runs; ++r) {
    for (const g of [browsers, foxglove]) { g.ages = []; g.count = 0; g.recording = true; }
    const w0 = cpuTicks(web.pid), h0 = cpuTicks(handd.pid), t0 = performance.now();
    await sleep(seconds * 1000);
    const w1 = cpuTicks(web.pid), h1 = cpuTicks(handd.pid), dt = (performance.now() - t0) / 1000;
    for (const g of [browsers, foxglove]) g.recording = false;
    const run = {
      browser_age_p50_ms: median(browsers.ages), browser_age_p99_ms: pct(browsers.ages, 0.99),
      browser_frames_per_s_each: browsers.count / dt / 32,
      foxglove_age_p50_ms: median(foxglove.ages), foxglove_age_p99_ms: pct(foxglove.ages, 0.99),
      foxglove_frames_per_s_each: foxglove.count / dt / 2,
      gateway_cpu_pct: ((w1 - w0) / 100 / dt) * 100, daemon_cpu_pct: ((h1 - h0) / 100 / dt) * 100,
    };
    results.push(run);
    console.log(`run ${r + 1}: ` + Object.entries(run).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', '));
  }
  const keys = Object.keys(results[0]);
  const summary = Object.fromEntries(keys.map((k) => [k, median(results.map((x) => x[k]))]));
  summary.load_average = fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
  console.log('median of runs: ' + JSON.stringify(summary));
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify({ runs: results, median: summary }, null, 2));
  for (const s of sockets) s.terminate();
  web.kill('SIGTERM'); handd.kill('SIGTERM');
  await sleep(500);
  fs.rmSync(tmp, { recursive: true, force: true });
  process.exit(0);
})();
