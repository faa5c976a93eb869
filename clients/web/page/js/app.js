// The page: the gateway's Foxglove-protocol channels in, the newest frame drawn at the display's
// rate (requestAnimationFrame), pause and step.
import { Msg } from './protobuf.js';
import { FoxgloveClient } from './foxglove.js';
import { HandScene } from './scene.js';
import { Plots } from './plots.js';

const SPAN_S = 5;
const $ = (id) => document.getElementById(id);
const view = new HandScene($('view'));
const plots = new Plots($('mu'), $('timeline'), SPAN_S);
$('span-s').textContent = SPAN_S;

let welcome = null, status = null;
// The WebSocket's state, and the gateway's word that handd is down (its text; null: up).
let linkText = 'connecting', linkOk = false, daemonDown = null;
// The scene's objects by id, taken from each Welcome once: a frame looks its objects up in it
// (made for every frame, it parsed the whole scene of the Welcome again 60 times a second).
let objectsById = new Map();
let newest = null, newestAt = 0, shown = null;
let paused = false, stepOnce = false;
let received = 0, rate = 0, rateSince = performance.now();
// What the page has drawn, for tests and the console: frames applied, the last one's seq.
window.handd = { applied: 0, seq: 0 };

const url = (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/';
new FoxgloveClient(url, [
  // The page asks for the display's rate: more frames than it draws would only be dropped.
  // Acked: one frame in flight, so a slow tab or link gets the newest, not a backlog.
  { topic: '/handd/frame', maxRateHz: 60, acked: true },
  { topic: '/handd/welcome' },
  { topic: '/handd/status' },
], (topic, bytes) => {
  if (topic === '/handd/frame') { newest = bytes.slice(); newestAt = performance.now(); ++received; }
  else if (topic === '/handd/welcome') {
    welcome = new Msg(bytes.slice());
    objectsById = new Map(welcome.msg(6).msgs(1).map((o) => [o.num(1), o]));
  }
  else if (topic === '/handd/status') status = new Msg(bytes.slice());
}, (text, ok) => {
  // A new connection: the gateway says again, at once, if handd is still down.
  linkText = text; linkOk = ok; daemonDown = null;
  showLink();
}, (up, message) => {
  // The last Status was a daemon that is gone: the devices are not "streaming" now.
  daemonDown = up ? null : message;
  if (!up) status = null;
  showLink();
});

function showLink() {
  const down = linkOk && daemonDown !== null;
  $('link').textContent = down ? 'handd down' : linkText;
  $('link').className = down ? 'bad' : linkOk ? 'ok' : 'bad';
  $('link').title = down ? daemonDown : '';
}

$('pause').onclick = () => {
  paused = !paused;
  $('pause').textContent = paused ? 'resume' : 'pause';
  $('step').disabled = !paused;
};
$('step').onclick = () => { stepOnce = true; };

// Every hand of a frame: its `hands` (protocol minor 9), else the top-level fields.
function handsOf(frame) {
  const hands = frame.msgs(16);
  if (hands.length) return hands.slice(0, 2).map((h) => ({ sensors: h.msgs(6), joints: h.msgs(7) }));
  return [{ sensors: frame.msgs(10), joints: frame.msgs(12) }];
}
function handModels() {
  if (!welcome) return [];
  const hands = welcome.msgs(12);
  return hands.length ? hands : [welcome.msg(5)];
}

function apply(bytes) {
  const frame = new Msg(bytes);
  const models = handModels();
  const defaultMuMax = welcome ? welcome.msg(8).num(10) : 0;
  const hands = handsOf(frame).map((h, i) => {
    const radii = new Map((models[i] ? models[i].msgs(3) : []).map((s) => [s.num(1), s.num(5)]));
    return { ...h, radii };
  });
  const objects = frame.msgs(11).map((o) => {
    const shape = objectsById.get(o.num(1));
    return shape ? { shape: shape.msg(2), pose: o.msg(2), grasp: o.num(5) } : null;
  }).filter(Boolean);
  view.update(hands, objects);
  const sensors = [];
  hands.forEach((h, i) => {
    for (const s of h.sensors) {
      const state = s.num(2);
      const object = objectsById.get(s.int(4));
      const muMax = object && object.num(4) > 0 ? object.num(4) : defaultMuMax;
      const ratio = state === 1 || !(muMax > 0) ? null : s.num(13) / muMax;
      sensors.push({ key: i * 100 + s.num(1), state, ratio });
    }
  });
  plots.add(frame.num(3), sensors);
  shown = frame;
  window.handd.applied += 1;
  window.handd.seq = frame.num(1);
}

function text() {
  const now = performance.now();
  if (now - rateSince > 1000) { rate = (received * 1000) / (now - rateSince); received = 0; rateSince = now; }
  if (shown) {
    // The frame's tick on the daemon's wall clock against this one's: their clocks' difference
    // is in it when the page runs on another machine.
    const age = Date.now() - shown.num(5) / 1e6;
    $('frame').textContent =
      `seq ${shown.num(1)}  t ${shown.num(3).toFixed(2)} s  hands ${handsOf(shown).length}\n` +
      `age ${age.toFixed(1)} ms  ${rate.toFixed(0)} frames/s` + (paused ? '  (paused)' : '');
  }
  // The daemon's status when the gateway may ask for it, else the devices its Welcome listed.
  const devices = status ? status.msgs(1) : welcome ? welcome.msgs(11) : null;
  if (daemonDown !== null) {
    $('devices').textContent = daemonDown;
  } else if (devices) {
    const roles = { 1: 'glove', 2: 'tracker' }, states = { 1: 'connecting', 2: 'streaming', 3: 'LOST' };
    const lines = devices.map((d) =>
      `${(roles[d.num(1)] || '?').padEnd(8)} ${states[d.num(8)] || (d.bool(3) ? 'up' : 'down')}` +
      `  ${d.num(4).toFixed(0)} Hz  age ${(d.int(5) / 1e6).toFixed(1)} ms  ${d.str(2)}`);
    if (status) {
      const loop = status.msg(2);
      lines.push(`loop     ${loop.num(2).toFixed(0)} Hz, p99 jitter ${loop.num(7).toFixed(0)} µs`);
    } else lines.push('(as the session started: no status without the token, docs/web.md)');
    $('devices').textContent = lines.join('\n');
  }
}

function tick() {
  if (newest && (!paused || stepOnce)) {
    try { apply(newest); } catch (e) { console.error('frame:', e); }
    newest = null;
    stepOnce = false;
  }
  view.render();
  plots.draw();
  text();
  requestAnimationFrame(tick);
}
requestAnimationFrame(tick);
