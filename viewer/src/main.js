// cdcr view: the page. Reads the data block written by python/cdcr/viewer.py, builds the
// 3D scene, the linked plots and the playback controls. `window.cdcrViewer` exposes the
// state (for tests and the console): see docs/viewer.md.
import { decodeRun, nearestFrame, frameAtOrBefore } from './data.js';
import { RobotScene } from './scene.js';
import { Plot, fmtExact } from './plots.js';
import { cssColor } from './colors.js';
import { STYLE } from './style.js';

const SPEEDS = [0.01, 0.05, 0.1, 0.25, 0.5, 1, 2, 5];

function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v; else if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  e.append(...children);
  return e;
}

class Viewer {
  constructor(root, data) {
    this.data = data;
    this.decoded = new Map();
    this.playing = false;
    this.speed = data.kind === 'static' ? 1 : 0.1;
    const style = el('style');
    style.textContent = STYLE;
    document.head.appendChild(style);
    const kindText = { response: 'open-loop run', closed_loop: 'closed-loop run', tracking: 'tracking run', static: 'static sweep', compare: 'controller comparison' }[data.kind] || data.kind;
    this.title = el('div', { class: 'title' }, el('b', { text: data.title }), el('span', { text: ` ${kindText}${data.status ? ` (${data.status})` : ''}` }));
    this.selectors = el('div', { class: 'selectors' });
    this.legend = el('div', { class: 'legend' });
    this.sceneBox = el('div', { class: 'scene', id: 'scene' });
    this.plotsBox = el('div', { class: 'plots', id: 'plots' });
    this.playButton = el('button', { id: 'play', title: 'play / pause (space)', text: '▶' });
    this.speedSelect = el('select', { id: 'speed', title: 'playback speed (simulated time per real second)' });
    for (const s of SPEEDS) this.speedSelect.append(el('option', { value: String(s), text: `${s}×` }));
    this.speedSelect.value = String(this.speed);
    this.slider = el('input', { id: 'time-slider', type: 'range', min: '0', max: '0', step: '1', value: '0' });
    this.timeLabel = el('span', { id: 'time-label', class: 'time' });
    this.resetButton = el('button', { id: 'reset-view', title: 'reset the camera', text: '⟲' });
    this.controls = el('div', { class: 'controls' }, this.playButton, this.speedSelect, this.slider, this.timeLabel, this.resetButton);
    root.append(el('div', { class: 'top' }, this.title, this.selectors, this.legend),
                el('div', { class: 'main' }, this.sceneBox, this.plotsBox), this.controls);
    this.scene = new RobotScene(this.sceneBox);
    this.playButton.addEventListener('click', () => this.toggle());
    this.speedSelect.addEventListener('change', () => { this.speed = Number(this.speedSelect.value); });
    this.slider.addEventListener('input', () => { this.pause(); this.setFrame(Number(this.slider.value)); });
    this.resetButton.addEventListener('click', () => this.scene.resetCamera());
    window.addEventListener('keydown', (e) => {
      if (e.target.tagName === 'SELECT') return;
      if (e.key === ' ') { e.preventDefault(); this.toggle(); }
      if (e.key === 'ArrowRight') { this.pause(); this.setFrame(this.frame + 1); }
      if (e.key === 'ArrowLeft') { this.pause(); this.setFrame(this.frame - 1); }
    });
    new ResizeObserver(() => { for (const p of this.plots || []) p.draw(); }).observe(this.plotsBox);
    this._buildSelectors();
    this.state = {};
    this.loop = this.loop.bind(this);
  }

  _buildSelectors() {
    const runs = this.data.runs;
    if (runs.length < 2) return;
    const groups = [...new Set(runs.map((r) => r.group))];
    const labels = [...new Set(runs.map((r) => r.label))];
    this.groupSelect = el('select', { id: 'group', title: 'task' });
    for (const g of groups) this.groupSelect.append(el('option', { value: g, text: g }));
    this.labelSelect = el('select', { id: 'run', title: 'controller' });
    for (const l of labels) this.labelSelect.append(el('option', { value: l, text: l }));
    const change = () => {
      const i = runs.findIndex((r) => r.group === this.groupSelect.value && r.label === this.labelSelect.value);
      if (i >= 0) this.setRun(i, { keepX: true });
    };
    this.groupSelect.addEventListener('change', change);
    this.labelSelect.addEventListener('change', change);
    this.selectors.append(el('label', { text: 'task ' }, this.groupSelect), el('label', { text: ' controller ' }, this.labelSelect));
  }

  async run(i) {
    if (!this.decoded.has(i)) this.decoded.set(i, await decodeRun(this.data.runs[i]));
    return this.decoded.get(i);
  }

  async setRun(i, { keepX = false } = {}) {
    const x = keepX && this.current ? this.current.frameX[this.frame] : null;
    const run = await this.run(i);
    this.runIndex = i;
    this.current = run;
    const layout = this.data.geometries[run.meta.geometry];
    this.scene.setRun(layout, run);
    if (this.groupSelect) { this.groupSelect.value = run.meta.group; this.labelSelect.value = run.meta.label; }
    this.plotsBox.innerHTML = '';
    this.plots = run.meta.plots.map((spec) => new Plot(this.plotsBox, spec, (xv) => { this.pause(); this.setFrame(nearestFrame(run.frameX, xv)); }));
    for (const p of this.plots) p.setRun(run);
    this.slider.max = String(run.frameX.length - 1);
    this._legend(run);
    this.setFrame(x === null ? 0 : nearestFrame(run.frameX, x));
  }

  _legend(run) {
    const fmax = this.scene.fmax;
    const stops = [0, 0.25, 0.5, 0.75, 1].map((u) => `${cssColor(u)} ${100 * u}%`).join(',');
    this.legend.innerHTML = '';
    this.legend.append(el('span', { text: 'cable tension 0 ' }),
                       el('span', { class: 'bar', style: `background:linear-gradient(to right,${stops})` }),
                       el('span', { text: ` ${fmtExact(fmax).replace(/\.?0+$/, '')} N` }));
    if (run.meta.frame_samples && run.frameSamples.length < run.meta.samples)
      this.legend.append(el('span', { class: 'note', text: ` · 3D every ${run.frameSamples[1] - run.frameSamples[0]}th sample (${run.frameSamples.length} of ${run.meta.samples})` }));
  }

  setFrame(f) {
    const run = this.current;
    if (!run) return;
    f = Math.min(Math.max(Math.round(f), 0), run.frameX.length - 1);
    this.frame = f;
    const tip = this.scene.showFrame(run, f);
    const sample = run.frameSamples[f];
    this.slider.value = String(f);
    const xv = run.x[sample];
    this.timeLabel.textContent = `${run.meta.x_label} = ${fmtExact(xv)} ${run.meta.x_unit}`;
    for (const p of this.plots) p.cursor(sample);
    const readout = {};
    for (const p of this.plots) Object.assign(readout, p.values);
    this.state = {
      run: this.runIndex, label: run.meta.label, group: run.meta.group, frame: f, frames: run.frameX.length,
      sample, samples: run.meta.samples, x: xv, tip: [tip.x, tip.y, tip.z],
      sheets: this.scene.sheetCount, cables: this.scene.cables.length, cablePieces: this.scene.cablePieces,
      tensions: { ...this.scene.cableTensions }, readout,
      drawnPoints: this.plots.map((p) => p.drawnPoints), playing: this.playing,
    };
  }

  toggle() { if (this.playing) this.pause(); else this.play(); }

  play() {
    const run = this.current;
    if (!run) return;
    if (this.frame >= run.frameX.length - 1) this.setFrame(0);
    this.playing = true;
    this.playX = run.frameX[this.frame];
    this.lastTime = null;
    this.playButton.textContent = '❚❚';
  }

  pause() {
    this.playing = false;
    this.playButton.textContent = '▶';
    if (this.state) this.state.playing = false;
  }

  loop(now) {
    const run = this.current;
    if (this.playing && run) {
      if (this.lastTime !== null) {
        const span = run.frameX[run.frameX.length - 1] - run.frameX[0];
        // A static sweep plays its whole range in 5 s at 1x; a time run in simulated seconds.
        const rate = this.data.kind === 'static' ? span / 5 : 1;
        this.playX += (now - this.lastTime) / 1000 * this.speed * rate;
        const f = frameAtOrBefore(run.frameX, this.playX);
        if (f !== this.frame) this.setFrame(f);
        if (this.playX >= run.frameX[run.frameX.length - 1]) this.pause();
      }
      this.lastTime = now;
    }
    if (this.scene.dirty) this.scene.render();
    requestAnimationFrame(this.loop);
  }
}

async function start() {
  const root = document.getElementById('cdcr-viewer');
  const data = JSON.parse(document.getElementById('cdcr-data').textContent);
  const viewer = new Viewer(root, data);
  await viewer.setRun(0);
  // FILE.html#t=1.5 (or #x=...) opens at that time (tension for a static sweep).
  const m = /[#&](?:t|x)=([-+0-9.eE]+)/.exec(window.location.hash);
  if (m && Number.isFinite(Number(m[1]))) viewer.setFrame(nearestFrame(viewer.current.frameX, Number(m[1])));
  viewer.scene.render();
  requestAnimationFrame(viewer.loop);
  return viewer;
}

window.cdcrViewer = {
  ready: null,   // resolves to true once the first frame is drawn
  runs: null,    // [{label, group}]
  _viewer: null,
  get state() { return this._viewer ? this._viewer.state : null; },
  setFrame(f) { this._viewer.pause(); this._viewer.setFrame(f); return this.state; },
  frameForX(x) { return nearestFrame(this._viewer.current.frameX, x); },
  async setRun(i) { await this._viewer.setRun(i, { keepX: true }); return this.state; },
  play() { this._viewer.play(); },
  pause() { this._viewer.pause(); },
  render() { this._viewer.scene.render(); },
};
window.cdcrViewer.ready = start().then((v) => {
  window.cdcrViewer._viewer = v;
  window.cdcrViewer.runs = v.data.runs.map((r) => ({ label: r.label, group: r.group }));
  return true;
}, (e) => {
  console.error(`cdcr view: ${e && e.stack ? e.stack : e}`);
  const root = document.getElementById('cdcr-viewer');
  if (root) root.prepend(Object.assign(document.createElement('pre'), { className: 'error', textContent: String(e) }));
  return false;
});
