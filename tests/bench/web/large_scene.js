// make bench: handd-web in a large scene. For each object count, handd (sim:demo, 1 kHz) with a
// scene of that many spheres out of the hand's reach, handd-web in front of it, and one viewer:
// `foxglove`, a Foxglove-protocol subscriber on /handd/scene and /handd/frame that wants every
// message (no rate, no ack, as Foxglove's 3D panel subscribes), or `page`, one subscribed as
// the page is (/handd/frame, maxRateHz 60, acked). Per run: messages/s and MB/s of each
// channel, the gateway's CPU (% of one core). A second gateway binary (BEFORE) runs in turn
// with the build's, run by run, for a before/after in the same minutes.
// Usage: node large_scene.js BUILD_DIR [counts, e.g. 1024,16384] [runs] [seconds] [json-out]
//        [viewers: foxglove,page] [BEFORE: another handd-web]
'use strict';
const { spawn } = require('child_process');
const fs = require('fs');
const path = require('path');
const WebSocket = require(process.env.HANDD_WEB_NODE_MODULES + '/ws');

const [build, countsText = '1024,10000,16384', runsText = '3', secondsText = '8', jsonOut,
  viewersText = 'foxglove,page', before] = process.argv.slice(2);
const viewers = viewersText.split(',');
const counts = countsText.split(',').map(Number);
const runs = Number(runsText), seconds = Number(secondsText);
const tmp = fs.mkdtempSync('/tmp/handd-web-scene-');
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
const cpuTicks = (pid) => {
  const f = fs.readFileSync(`/proc/${pid}/stat`, 'utf8').split(') ')[1].split(' ');
  return Number(f[11]) + Number(f[12]); // utime + stime, in clock ticks (100 Hz)
};
const median = (a) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]; };

// Spheres on a 32-wide grid 1 m from the hand: nothing touches them, every frame lists them all
// (the gateway's frames carry the library's complete objects).
function sceneFile(n) {
  const file = path.join(tmp, `scene_${n}.toml`);
  let text = '';
  for (let i = 0; i < n; ++i) {
    text += `[[object]]\nid = ${i + 1}\nshape = "sphere"\nradius = 0.02\n` +
      `position = [${(1 + 0.05 * (i % 32)).toFixed(3)}, ${(1 + 0.05 * Math.floor(i / 32)).toFixed(3)}, 0.5]\n\n`;
  }
  fs.writeFileSync(file, text);
  return file;
}

async function runOnce(web_bin, sock, viewer) {
  const web = spawn(web_bin, ['--connect', `unix:${sock}`, '--listen', '127.0.0.1:0'],
    { stdio: ['ignore', 'pipe', 'ignore'] });
  const port = await new Promise((resolve) => web.stdout.on('data', (d) => {
    const m = /http:\/\/127\.0\.0\.1:(\d+)\//.exec(d.toString()); if (m) resolve(Number(m[1]));
  }));
  const got = { scene: { count: 0, bytes: 0 }, frame: { count: 0, bytes: 0 } };
  let recording = false;
  const ws = new WebSocket(`ws://127.0.0.1:${port}/`, ['foxglove.websocket.v1']);
  ws.binaryType = 'nodebuffer';
  ws.on('error', () => {});
  ws.on('message', (d, binary) => {
    if (!binary) {
      const m = JSON.parse(d);
      if (m.op === 'advertise') {
        const id = (topic) => m.channels.find((c) => c.topic === topic).id;
        const subscriptions = viewer === 'page'
          ? [{ id: 2, channelId: id('/handd/frame'), maxRateHz: 60, acked: true }]
          : [{ id: 1, channelId: id('/handd/scene') }, { id: 2, channelId: id('/handd/frame') }];
        ws.send(JSON.stringify({ op: 'subscribe', subscriptions }));
      }
      return;
    }
    if (d[0] !== 1) return;
    const sub = d.readUInt32LE(1);
    if (viewer === 'page') ws.send('{"op":"ack","subscriptionId":2}');
    if (!recording) return;
    const g = sub === 1 ? got.scene : got.frame;
    g.count += 1;
    g.bytes += d.length;
  });
  await sleep(2000);
  recording = true;
  const w0 = cpuTicks(web.pid), t0 = performance.now();
  await sleep(seconds * 1000);
  const w1 = cpuTicks(web.pid), dt = (performance.now() - t0) / 1000;
  recording = false;
  ws.terminate();
  web.kill('SIGTERM');
  await new Promise((resolve) => web.on('exit', resolve));
  return {
    scene_per_s: got.scene.count / dt, scene_mb_per_s: got.scene.bytes / dt / 1e6,
    frames_per_s: got.frame.count / dt, frame_mb_per_s: got.frame.bytes / dt / 1e6,
    gateway_cpu_pct: ((w1 - w0) / 100 / dt) * 100,
  };
}

(async () => {
  const gateways = before ? { before, after: `${build}/clients/web/handd-web` }
    : { after: `${build}/clients/web/handd-web` };
  const results = {};
  for (const n of counts) {
    const sock = path.join(tmp, `handd_${n}.sock`);
    const handd = spawn(`${build}/daemon/handd`, ['--glove', 'sim:demo', '--tracker', 'sim:demo',
      '--scene', sceneFile(n), '--listen', `unix:${sock}`], { stdio: 'ignore' });
    await sleep(2500);
    results[n] = {};
    const names = [];
    for (const viewer of viewers)
      for (const g of Object.keys(gateways)) names.push([`${viewer} ${g}`, viewer, gateways[g]]);
    for (const [name] of names) results[n][name] = [];
    for (let r = 0; r < runs; ++r) {
      for (const [name, viewer, bin] of names) {
        const run = await runOnce(bin, sock, viewer);
        results[n][name].push(run);
        console.log(`${n} objects, run ${r + 1}, ${name}: ` +
          Object.entries(run).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(', '));
      }
    }
    for (const [name] of names) {
      const keys = Object.keys(results[n][name][0]);
      const m = Object.fromEntries(keys.map((k) => [k, median(results[n][name].map((x) => x[k]))]));
      results[n][`${name} median`] = m;
      console.log(`${n} objects, median of runs, ${name}: ` +
        Object.entries(m).map(([k, v]) => `${k} ${v.toFixed(1)}`).join(', '));
    }
    handd.kill('SIGTERM');
    await new Promise((resolve) => handd.on('exit', resolve));
  }
  results.load_average = fs.readFileSync('/proc/loadavg', 'utf8').split(' ').slice(0, 3).join(' ');
  if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(results, null, 2));
  fs.rmSync(tmp, { recursive: true, force: true });
  process.exit(0);
})();
