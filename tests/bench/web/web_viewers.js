// make bench: handd-web in front of handd (sim:roll-sphere, 1 kHz) with 32 browser-like viewers
// (the page's subscription: /handd/frame at maxRateHz 60, acked) and 2 Foxglove-protocol
// subscribers wanting every frame (no rate, no ack); per run: frame age at receipt (the
// receiver's wall clock minus the frame's tick_wall_ns, the Message Data timestamp) p50/p99
// per group, messages/s, and the gateway's and the daemon's CPU (% of one core, /proc/PID/stat).
// Modes: ws (plain WebSocket) and wss (the gateway's TLS, a test CA made with the openssl CLI);
// with several, each run does each mode in turn with a fresh gateway, so they share the host's
// load.
// Usage: node web_viewers.js BUILD_DIR [runs] [seconds] [json-out] [modes, e.g. ws,wss]
'use strict';
const { spawn, execSync } = require('child_process');
const fs = require('fs');
const path = require('path');
const WebSocket = require(process.env.HANDD_WEB_NODE_MODULES + '/ws');

const [build, runsText = '3', secondsText = '10', jsonOut, modesText = 'ws'] = process.argv.slice(2);
const runs = Number(runsText), seconds = Number(secondsText), modes = modesText.split(',');
const tmp = fs.mkdtempSync('/tmp/handd-web-bench-');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const nowNs = () => (performance.timeOrigin + performance.now()) * 1e6;
const cpuTicks = (pid) => {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return Number(f[11]) + Number(f[12]); // utime + stime, in clock ticks (100 Hz)
};
const pct = (a, q) => { if (!a.length) return NaN; const s = [...a].sort((x, y) => x - y); return s[Math.min(s.length - 1, Math.floor(q * s.length))]; };
const median = (a) => pct(a, 0.5);

// A CA and a localhost certificate it signed, for the wss mode.
function makePki() {
  const ec = '-newkey ec -pkeyopt ec_paramgen_curve:prime256v1 -nodes';
  fs.writeFileSync(path.join(tmp, 'san.cnf'), 'subjectAltName=DNS:localhost\n');
  execSync(`openssl req -x509 ${ec} -keyout ca.key -out ca.pem -days 2 -subj /CN=bench-ca && ` +
    `openssl req ${ec} -keyout server.key -out server.csr -subj /CN=localhost && ` +
    'openssl x509 -req -in server.csr -CA ca.pem -CAkey ca.key -CAcreateserial -out server.pem ' +
    '-days 2 -extfile san.cnf', { cwd: tmp, stdio: 'ignore' });
  return fs.readFileSync(path.join(tmp, 'ca.pem'));
}

function viewer(url, ca, group, acked, maxRateHz) {
  const ws = new WebSocket(url, ['foxglove.websocket.v1'], ca ? { ca } : {});
  ws.binaryType = 'nodebuffer';
  ws.on('error', () => {});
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

async function runOnce(mode, sock, handd, ca) {
  const args = ['--connect', `unix:${sock}`, '--listen', '127.0.0.1:0'];
  if (mode === 'wss')
    args.push('--tls-cert', path.join(tmp, 'server.pem'), '--tls-key', path.join(tmp, 'server.key'));
  const web = spawn(`${build}/clients/web/handd-web`, args, { stdio: ['ignore', 'pipe', 'ignore'] });
  const port = await new Promise((resolve) => web.stdout.on('data', (d) => {
    const m = /https?:\/\/127\.0\.0\.1:(\d+)\//.exec(d.toString()); if (m) resolve(Number(m[1]));
  }));
  const url = mode === 'wss' ? `wss://localhost:${port}/` : `ws://127.0.0.1:${port}/`;
  const browsers = { ages: [], count: 0, recording: false };
  const foxglove = { ages: [], count: 0, recording: false };
  const sockets = [];
  for (let i = 0; i < 32; ++i) sockets.push(viewer(url, mode === 'wss' && ca, browsers, true, 60));
  for (let i = 0; i < 2; ++i) sockets.push(viewer(url, mode === 'wss' && ca, foxglove, false, 0));
  await sleep(2000);
  for (const g of [browsers, foxglove]) g.recording = true;
  const w0 = cpuTicks(web.pid), h0 = cpuTicks(handd.pid), t0 = performance.now();
  await sleep(seconds * 1000);
  const w1 = cpuTicks(web.pid), h1 = cpuTicks(handd.pid), dt = (performance.now() - t0) / 1000;
  for (const g of [browsers, foxglove]) g.recording = false;
  for (const s of sockets) s.terminate();
  web.kill('SIGTERM');
  await new Promise((resolve) => web.on('exit', resolve));
  return {
    browser_age_p50_ms: median(browsers.ages), browser_age_p99_ms: pct(browsers.ages, 0.99),
    browser_frames_per_s_each: browsers.count / dt / 32,
    foxglove_age_p50_ms: median(foxglove.ages), foxglove_age_p99_ms: pct(foxglove.ages, 0.99),
    foxglove_frames_per_s_each: foxglove.count / dt / 2,
    gateway_cpu_pct: ((w1 - w0) / 100 / dt) * 100, daemon_cpu_pct: ((h1 - h0) / 100 / dt) * 100,
  };
}

(async () => {
  const ca = modes.includes('wss') ? makePki() : null;
  const sock = path.join(tmp, 'handd.sock');
  const handd = spawn(`${build}/daemon/handd`, ['--glove', 'sim:roll-sphere', '--tracker', 'sim:roll-sphere',
    '--listen', `unix:${sock}`, '--listen', 'tcp://127.0.0.1:0'], { stdio: 'ignore' });
  await sleep(1500);
  const results = Object.fromEntries(modes.map((m) => [m, []]));
  for (let r = 0; r < runs; ++r) {
    for (const mode of modes) {
      const run = await runOnce(mode, sock, handd, ca);
      results[mode].push(run);
      console.log(`run ${r + 1} ${mode}: ` + Object.entries(run).map(([k, v]) => `${k} ${v.toFixed(2)}`).join(', '));
    }
  }
  const summaries = {};
  for (const mode of modes) {
    const keys = Object.keys(results[mode][0]);
    summaries[mode] = Object.fromEntries(keys.map((k) => [k, median(results[mode].map((x) => x[k]))]));
    summaries[mode].load_average = fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
    console.log(`median of runs, ${mode}: ` + JSON.stringify(summaries[mode]));
  }
  // One mode: the file keeps its earlier shape ({runs, median}); several: one such per mode.
  const out = modes.length === 1 ? { runs: results[modes[0]], median: summaries[modes[0]] }
    : Object.fromEntries(modes.map((m) => [m, { runs: results[m], median: summaries[m] }]));
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(out, null, 2));
  handd.kill('SIGTERM');
  await sleep(500);
  fs.rmSync(tmp, { recursive: true, force: true });
  process.exit(0);
})();
