// Live plots on 2D canvases: µ/µmax of every sensor, and every sensor's contact state, over
// the last seconds.
import { STATE_COLOURS } from './scene.js';

const css = (hex) => '#' + hex.toString(16).padStart(6, '0');
const hue = (i, n) => `hsl(${Math.round((360 * i) / Math.max(n, 1))}, 70%, 60%)`;

export class Plots {
  constructor(muCanvas, timelineCanvas, spanSeconds) {
    this.mu = muCanvas.getContext('2d');
    this.timeline = timelineCanvas.getContext('2d');
    this.span = spanSeconds;
    this.samples = []; // {t, sensors: [{key, state, ratio}]}
  }

  // t: seconds (the frame's model time); sensors: [{key, state, ratio (null when free)}]
  add(t, sensors) {
    const last = this.samples[this.samples.length - 1];
    if (last && t < last.t) this.samples = []; // a new run: time went back
    this.samples.push({ t, sensors });
    while (this.samples.length && this.samples[0].t < t - this.span) this.samples.shift();
  }

  draw() {
    const n = this.samples.length;
    if (n === 0) return;
    const t1 = this.samples[n - 1].t, t0 = t1 - this.span;
    const keys = [...new Set(this.samples.flatMap((s) => s.sensors.map((x) => x.key)))].sort((a, b) => a - b);
    this.drawMu(t0, keys);
    this.drawTimeline(t0, keys);
  }

  drawMu(t0, keys) {
    const g = this.mu, w = g.canvas.width, h = g.canvas.height, top = 1.5;
    g.clearRect(0, 0, w, h);
    const y = (v) => h - (Math.min(v, top) / top) * h;
    g.strokeStyle = '#556'; g.setLineDash([4, 4]);
    g.beginPath(); g.moveTo(0, y(1)); g.lineTo(w, y(1)); g.stroke(); g.setLineDash([]);
    g.fillStyle = '#889'; g.fillText('1', 2, y(1) - 2);
    keys.forEach((key, k) => {
      g.strokeStyle = hue(k, keys.length); g.lineWidth = 1.5;
      g.beginPath();
      let pen = false;
      for (const s of this.samples) {
        const x = ((s.t - t0) / this.span) * w;
        const v = s.sensors.find((q) => q.key === key);
        if (!v || v.ratio === null) { pen = false; continue; }
        const py = y(Number.isFinite(v.ratio) ? v.ratio : top);
        if (pen) g.lineTo(x, py); else g.moveTo(x, py);
        pen = true;
      }
      g.stroke();
    });
  }

  drawTimeline(t0, keys) {
    const g = this.timeline, w = g.canvas.width, h = g.canvas.height;
    g.clearRect(0, 0, w, h);
    if (!keys.length) return;
    const row = h / keys.length;
    for (let i = 0; i < this.samples.length; ++i) {
      const s = this.samples[i];
      const x0 = ((s.t - t0) / this.span) * w;
      const x1 = i + 1 < this.samples.length ? ((this.samples[i + 1].t - t0) / this.span) * w : w;
      for (const v of s.sensors) {
        g.fillStyle = css(STATE_COLOURS[v.state] || STATE_COLOURS[1]);
        g.fillRect(x0, keys.indexOf(v.key) * row, Math.max(x1 - x0, 1), Math.max(row - 1, 1));
      }
    }
  }
}
