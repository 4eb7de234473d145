// Linked plots (canvas 2D): each series is drawn decimated to at most four points per pixel
// column (first, min, max, last of the samples in it), so a 10 001-sample run costs what a
// 1 000-pixel one does; the cursor and its read-out use the exact sample under it.
const SERIES_COLORS = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f'];
const PAD = { left: 58, right: 10, top: 6, bottom: 22 };

// Decimated polyline of y(x) over `width` pixel columns: [px, value] pairs.
export function decimate(x, y, x0, x1, width) {
  const n = x.length, out = [];
  if (n <= 2 * width) {
    for (let i = 0; i < n; i++) out.push([(x[i] - x0) / (x1 - x0 || 1) * width, y[i]]);
    return out;
  }
  let i = 0;
  for (let px = 0; px < width && i < n; px++) {
    const edge = x0 + (px + 1) / width * (x1 - x0);
    const start = i;
    let lo = Infinity, hi = -Infinity, ilo = i, ihi = i;
    while (i < n && (x[i] <= edge || px === width - 1)) {
      if (y[i] < lo) { lo = y[i]; ilo = i; }
      if (y[i] > hi) { hi = y[i]; ihi = i; }
      i++;
    }
    if (i === start) continue;
    const pts = [start, ilo, ihi, i - 1].filter((v, k, a) => a.indexOf(v) === k).sort((a, b) => a - b);
    for (const j of pts) out.push([(x[j] - x0) / (x1 - x0 || 1) * width, y[j]]);
  }
  return out;
}

export class Plot {
  constructor(container, spec, onPick) {
    this.spec = spec;
    const outer = document.createElement('div');
    outer.className = 'plot';
    const head = document.createElement('div');
    head.className = 'plot-head';
    const title = document.createElement('b');
    title.textContent = `${spec.title} [${spec.unit}]`;
    this.readout = document.createElement('span');
    this.readout.className = 'readout';
    head.append(title, this.readout);
    this.box = document.createElement('div');
    this.box.className = 'plot-area';
    this.base = document.createElement('canvas');
    this.overlay = document.createElement('canvas');
    this.box.append(this.base, this.overlay);
    outer.append(head, this.box);
    container.appendChild(outer);
    this.drawnPoints = 0;
    const pick = (e) => {
      if (!this.run) return;
      const r = this.overlay.getBoundingClientRect();
      const u = (e.clientX - r.left - PAD.left) / (r.width - PAD.left - PAD.right);
      onPick(this.x0 + Math.min(Math.max(u, 0), 1) * (this.x1 - this.x0));
    };
    let down = false;
    this.overlay.addEventListener('pointerdown', (e) => { down = true; this.overlay.setPointerCapture(e.pointerId); pick(e); });
    this.overlay.addEventListener('pointermove', (e) => { if (down) pick(e); });
    this.overlay.addEventListener('pointerup', () => { down = false; });
  }

  setRun(run) {
    this.run = run;
    this.series = this.spec.series.filter((s) => run.cols[s.column]);
    this.draw();
  }

  draw() {
    const run = this.run;
    if (!run) return;
    const dpr = window.devicePixelRatio || 1;
    const W = Math.max(this.box.clientWidth, 100), H = Math.max(this.box.clientHeight, 60);
    for (const c of [this.base, this.overlay]) { c.width = W * dpr; c.height = H * dpr; c.style.width = `${W}px`; c.style.height = `${H}px`; }
    const g = this.base.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, W, H);
    const x = run.x;
    this.x0 = x[0]; this.x1 = x[x.length - 1];
    if (this.x1 === this.x0) this.x1 = this.x0 + 1;
    const pw = W - PAD.left - PAD.right, ph = H - PAD.top - PAD.bottom;
    this.pw = pw; this.ph = ph;
    const k = this.spec.scale;
    let lo = Infinity, hi = -Infinity;
    const lines = this.series.map((s) => decimate(x, run.cols[s.column], this.x0, this.x1, Math.max(1, Math.round(pw))));
    for (const l of lines) for (const [, v] of l) { lo = Math.min(lo, v * k); hi = Math.max(hi, v * k); }
    if (!(hi > lo)) { const c = Number.isFinite(lo) ? lo : 0; lo = c - 1e-3 * (Math.abs(c) || 1); hi = c + 1e-3 * (Math.abs(c) || 1); }
    const m = 0.06 * (hi - lo);
    this.y0 = lo - m; this.y1 = hi + m;
    const Y = (v) => PAD.top + ph - (v * k - this.y0) / (this.y1 - this.y0) * ph;
    this.Y = Y;
    // axes, ticks
    g.strokeStyle = '#999'; g.lineWidth = 1; g.font = '11px sans-serif'; g.fillStyle = '#333';
    g.strokeRect(PAD.left, PAD.top, pw, ph);
    g.textAlign = 'right'; g.textBaseline = 'middle';
    for (const t of ticks(this.y0, this.y1, 4)) {
      const py = PAD.top + ph - (t - this.y0) / (this.y1 - this.y0) * ph;
      g.fillText(fmt(t), PAD.left - 4, py);
      g.strokeStyle = '#eee'; g.beginPath(); g.moveTo(PAD.left + 1, py); g.lineTo(PAD.left + pw - 1, py); g.stroke();
    }
    g.textAlign = 'center'; g.textBaseline = 'top';
    for (const t of ticks(this.x0, this.x1, 6)) g.fillText(fmt(t), PAD.left + (t - this.x0) / (this.x1 - this.x0) * pw, PAD.top + ph + 4);
    // series
    this.drawnPoints = 0;
    g.save();
    g.beginPath(); g.rect(PAD.left, PAD.top, pw, ph); g.clip();
    lines.forEach((l, j) => {
      const s = this.series[j];
      g.strokeStyle = seriesColor(s, j);
      g.lineWidth = 1.3;
      g.setLineDash(s.dashed ? [5, 4] : []);
      g.beginPath();
      l.forEach(([px, v], i) => { const X = PAD.left + px, YY = Y(v); if (i) g.lineTo(X, YY); else g.moveTo(X, YY); });
      g.stroke();
      this.drawnPoints += l.length;
    });
    g.restore();
    g.setLineDash([]);
    if (this.sample !== undefined) this.cursor(this.sample);
  }

  // The cursor at sample i: a vertical line, the exact values as dots and in the read-out.
  cursor(i) {
    this.sample = i;
    const run = this.run;
    if (!run || this.pw === undefined) return;
    const dpr = window.devicePixelRatio || 1;
    const g = this.overlay.getContext('2d');
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, this.overlay.width, this.overlay.height);
    const X = PAD.left + (run.x[i] - this.x0) / (this.x1 - this.x0) * this.pw;
    g.strokeStyle = '#000'; g.lineWidth = 1;
    g.beginPath(); g.moveTo(X, PAD.top); g.lineTo(X, PAD.top + this.ph); g.stroke();
    const parts = [];
    this.values = {};
    this.series.forEach((s, j) => {
      const v = run.cols[s.column][i];
      this.values[s.column] = v;
      g.fillStyle = seriesColor(s, j);
      g.beginPath(); g.arc(X, this.Y(v), 3, 0, 2 * Math.PI); g.fill();
      parts.push(`<span style="color:${seriesColor(s, j)}">${s.label}</span> ${fmtExact(v * this.spec.scale)}`);
    });
    this.readout.innerHTML = parts.join(' &nbsp; ');
  }
}

// A series' colour: its own index, or that of the series it belongs to (a set-point).
function seriesColor(s, j) {
  return SERIES_COLORS[(Number.isInteger(s.color) ? s.color : j) % SERIES_COLORS.length];
}

function ticks(a, b, n) {
  const span = b - a, step0 = span / n, mag = 10 ** Math.floor(Math.log10(step0));
  const step = [1, 2, 5, 10].map((f) => f * mag).find((s) => s >= step0) || step0;
  const out = [];
  for (let t = Math.ceil(a / step) * step; t <= b + 1e-12 * span; t += step) out.push(Math.abs(t) < 1e-12 * span ? 0 : t);
  return out;
}

function fmt(v) {
  const a = Math.abs(v);
  return a !== 0 && (a < 1e-3 || a >= 1e5) ? v.toExponential(1) : String(Number(v.toPrecision(4)));
}

export function fmtExact(v) {
  return Number.isFinite(v) ? v.toPrecision(8) : String(v);
}
