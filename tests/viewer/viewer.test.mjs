// The 3D viewer in a real headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core from viewer/node_modules): runs of every kind are made with the built CLI,
// turned into pages by `cdcr view`, and the pages are checked against the runs' CSV files.
//   CDCR_CLI=build/bin/cdcr CDCR_SOURCE_DIR=. node --test tests/viewer/viewer.test.mjs
import { after, before, describe, it } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { createRequire } from 'node:module';

const SRC = process.env.CDCR_SOURCE_DIR || path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
const CLI = process.env.CDCR_CLI || path.join(SRC, 'build/bin/cdcr');
const CHROMIUM = process.env.CDCR_CHROMIUM || '/usr/bin/chromium';
const { chromium } = createRequire(path.join(SRC, 'viewer/package.json'))('playwright-core');
const EX = path.join(SRC, 'examples/paper');
const TMP = fs.mkdtempSync(path.join(os.tmpdir(), 'cdcr-viewer-test-'));

// Runs the CLI without blocking, so that independent runs go in parallel.
function cdcr(...args) {
  return new Promise((resolve, reject) => {
    const p = spawn(CLI, args);
    let out = '', err = '';
    p.stdout.on('data', (d) => { out += d; });
    p.stderr.on('data', (d) => { err += d; });
    p.on('error', reject);
    p.on('close', (code) => resolve({ code, out, err }));
  });
}

async function mustRun(...args) {
  const r = await cdcr(...args);
  assert.equal(r.code, 0, `cdcr ${args.join(' ')}: exit ${r.code}\n${r.err}`);
  return r;
}

// A CSV written by cdcr (17 significant digits): Number() gives back the exact doubles.
function readCsv(file) {
  const lines = fs.readFileSync(file, 'utf8').split('\n').filter((l) => l && !l.startsWith('#'));
  const header = lines[0].split(',');
  const cols = Object.fromEntries(header.map((h) => [h, []]));
  for (const l of lines.slice(1)) l.split(',').forEach((v, j) => cols[header[j]].push(Number(v)));
  return cols;
}

async function makeView(dir, ...extra) {
  const out = path.join(TMP, `${path.basename(dir)}${extra.length ? '-' + extra.join('') : ''}.html`);
  const r = await cdcr('view', dir, '--out', out, ...extra);
  assert.equal(r.code, 0, `cdcr view ${dir}: ${r.err}`);
  assert.match(r.out, /view: .* MB/);
  return out;
}

let browser, profile;
const runs = {};

before(async () => {
  const dir = (name) => path.join(TMP, name);
  fs.writeFileSync(dir('compare.yaml'), [
    'name: two_controllers',
    `scenarios: [${path.join(EX, 'fig15a_module1.yaml')}]`,
    'controllers:',
    '  - {label: PID, set: [controller.preset=PID, duration=0.1]}',
    '  - {label: PID+ff, set: [controller.preset=PID, controller.feedforward=true, duration=0.1]}',
    ''].join('\n'));
  await Promise.all([
    mustRun('simulate', path.join(EX, 'fig7c_step_both.yaml'), '--out', dir('step'), '--duration', '0.1'),
    mustRun('simulate', path.join(EX, 'fig7a_step_cable11.yaml'), '--out', dir('long'), '--duration', '10', '--dt-out', '1e-3'),
    mustRun('simulate', path.join(EX, 'fig15c_both.yaml'), '--out', dir('closed'), '--duration', '0.2', '--set', 'controller.feedforward=true'),
    mustRun('track', path.join(EX, 'track_p2p.yaml'), '--out', dir('track'), '--workspace', '--set', 'workspace.samples=9'),
    mustRun('static', '--cables', '2_1', '--tension', '0:10:0.5', '--out', dir('static')),
    mustRun('compare', dir('compare.yaml'), '--out', dir('compare')),
  ]);
  const names = ['step', 'long', 'closed', 'track', 'static', 'compare'];
  const pages = await Promise.all([...names.map((n) => makeView(dir(n))), makeView(dir('long'), '--max-frames', '1001')]);
  names.forEach((n, i) => { runs[n] = { dir: dir(n), html: pages[i] }; });
  runs.decimated = { dir: dir('long'), html: pages[names.length] };
  profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cdcr-viewer-profile-'));
  browser = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 960, height: 640 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync'],
  });
});

after(async () => {
  if (browser) await browser.close();
  fs.rmSync(TMP, { recursive: true, force: true });
  if (profile) fs.rmSync(profile, { recursive: true, force: true });
});

// Opens a page, fails on any console error or warning, page error or request leaving the
// file. Chromium's own notes on its software GL driver ("[.WebGL-...] GL Driver Message ...
// GPU stall due to ReadPixels", from the screenshots) are not the page's and are let pass.
async function open(html) {
  const page = await browser.newPage();
  const problems = [];
  page.on('console', (m) => {
    if ((m.type() === 'error' || m.type() === 'warning') && !/^\[\.WebGL-[0-9a-fx]+\]GL Driver Message/.test(m.text()))
      problems.push(`console ${m.type()}: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:') && !r.url().startsWith('blob:')) problems.push(`request: ${r.url()}`); });
  await page.goto(`file://${html}`);
  assert.equal(await page.evaluate(() => window.cdcrViewer.ready), true, problems.join('\n'));
  return { page, problems };
}

// Moves the slider as a person does (its value, then an input event).
async function slide(page, x) {
  return page.evaluate((xv) => {
    const f = window.cdcrViewer.frameForX(xv);
    const s = document.getElementById('time-slider');
    s.value = String(f);
    s.dispatchEvent(new Event('input', { bubbles: true }));
    return window.cdcrViewer.state;
  }, x);
}

function assertTipAt(state, csv, label) {
  const i = state.sample;
  assert.equal(state.x, csv.t ? csv.t[i] : csv.tension[i], `${label}: x of sample ${i}`);
  for (const [j, a] of ['x', 'y', 'z'].entries())
    assert.ok(Math.abs(state.tip[j] - csv[`tip_${a}`][i]) <= 1e-9,
              `${label}: tip_${a} at sample ${i}: page ${state.tip[j]}, CSV ${csv[`tip_${a}`][i]}`);
}

// Fraction of the scene's pixels that differ from its background, and distinct colours.
async function sceneStats(page) {
  const png = await page.locator('#scene canvas').screenshot();
  return page.evaluate(async (b64) => {
    const img = await createImageBitmap(await (await fetch(`data:image/png;base64,${b64}`)).blob());
    const c = new OffscreenCanvas(img.width, img.height);
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, img.width, img.height).data;
    const bg = [d[0], d[1], d[2]];
    let differ = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) differ++;
      colours.add((d[i] >> 3) << 10 | (d[i + 1] >> 3) << 5 | (d[i + 2] >> 3));
    }
    return { differ: differ / (d.length / 4), colours: colours.size, width: img.width, height: img.height };
  }, png.toString('base64'));
}

describe('cdcr view in headless Chromium', () => {
  it('an open-loop run: the robot as drawn, the tip where the CSV says, a picture', async () => {
    const { page, problems } = await open(runs.step.html);
    const csv = readCsv(path.join(runs.step.dir, 'timeseries.csv'));
    let s = await page.evaluate(() => window.cdcrViewer.state);
    assert.equal(s.sheets, 30, 'sheets: 15 per module');
    assert.equal(s.cables, 4, 'cables: 2 per module');
    assert.equal(s.cablePieces, 90, 'cable pieces: (1 + 15) - 1 and (1 + 30) - 1 holes, twice');
    assert.equal(s.frames, csv.t.length, 'every sample has a frame');
    for (const t of [0, 0.0377, 0.1]) {
      s = await slide(page, t);
      assert.ok(Math.abs(s.x - t) <= 0.5e-4 + 1e-12, `slider to t = ${t} s gave t = ${s.x}`);
      assertTipAt(s, csv, `t = ${t}`);
      assert.equal(s.readout.theta1, csv.theta1[s.sample], 'read-out theta1 exact');
      assert.equal(s.readout.F1_1, csv.F1_1[s.sample], 'read-out F1_1 exact');
      assert.equal(s.tensions['2_1'], csv.F2_1[s.sample], 'cable 2_1 coloured by its tension');
    }
    await page.evaluate(() => window.cdcrViewer.render());
    const stats = await sceneStats(page);
    assert.ok(stats.differ > 0.02 && stats.colours > 20, `scene screenshot looks blank: ${JSON.stringify(stats)}`);
    assert.deepEqual(problems, []);
    await page.close();
  });

  it('a 10 s run at 1 ms (10 001 samples): plots decimated, every sample exact under the cursor', async () => {
    const { page, problems } = await open(runs.long.html);
    const csv = readCsv(path.join(runs.long.dir, 'timeseries.csv'));
    assert.equal(csv.t.length, 10001);
    const s0 = await page.evaluate(() => window.cdcrViewer.state);
    assert.equal(s0.frames, 10001);
    const width = await page.evaluate(() => document.getElementById('plots').clientWidth);
    for (const n of s0.drawnPoints) assert.ok(n > 0 && n <= 4 * 4 * width, `${n} points drawn on a ${width} px plot`);
    for (const t of [1.234, 9.8765, 10]) {
      const s = await slide(page, t);
      assert.ok(Math.abs(s.x - t) <= 0.5e-3 + 1e-12);
      assertTipAt(s, csv, `t = ${t}`);
      assert.equal(s.readout.theta1, csv.theta1[s.sample]);
    }
    // Playback advances the frames.
    await page.evaluate(() => { window.cdcrViewer.setFrame(0); window.cdcrViewer.play(); });
    await page.waitForFunction(() => window.cdcrViewer.state.frame > 3);
    await page.evaluate(() => window.cdcrViewer.pause());
    assert.deepEqual(problems, []);
    await page.close();
  });

  it('--max-frames 1001 keeps every 10th sample for the scene, exact at each', async () => {
    const { page, problems } = await open(runs.decimated.html);
    const csv = readCsv(path.join(runs.decimated.dir, 'timeseries.csv'));
    const s0 = await page.evaluate(() => window.cdcrViewer.state);
    assert.equal(s0.frames, 1001);
    const s = await slide(page, 4.321);
    assert.equal(s.sample % 10, 0);
    assert.ok(Math.abs(s.x - 4.321) <= 5e-3);
    assertTipAt(s, csv, 'decimated');
    assert.equal(s.readout.theta1, csv.theta1[s.sample]);
    assert.deepEqual(problems, []);
    await page.close();
  });

  it('a closed-loop run and a tracking run', async () => {
    for (const name of ['closed', 'track']) {
      const { page, problems } = await open(runs[name].html);
      const csv = readCsv(path.join(runs[name].dir, 'timeseries.csv'));
      const s = await slide(page, 0.15);
      assertTipAt(s, csv, name);
      assert.equal(s.readout.theta2_d, csv.theta2_d[s.sample], `${name}: set-point read-out`);
      if (name === 'track') assert.equal(s.readout.tip_error, csv.tip_error[s.sample]);
      assert.deepEqual(problems, []);
      await page.close();
    }
  });

  it('a static sweep: the slider runs over the tension', async () => {
    const { page, problems } = await open(runs.static.html);
    const csv = readCsv(path.join(runs.static.dir, 'static.csv'));
    const s = await slide(page, 7.5);
    assert.equal(s.x, 7.5);
    assertTipAt(s, csv, 'static');
    assert.equal(s.tensions['2_1'], 7.5);
    assert.equal(s.tensions['1_1'], 0);
    assert.deepEqual(problems, []);
    await page.close();
  });

  it('a comparison: one scene per controller, switchable', async () => {
    const { page, problems } = await open(runs.compare.html);
    const list = await page.evaluate(() => window.cdcrViewer.runs);
    assert.deepEqual(list.map((r) => r.label), ['PID', 'PID+ff']);
    for (const [i, r] of list.entries()) {
      await page.evaluate((k) => window.cdcrViewer.setRun(k), i);
      const s = await slide(page, 0.05);
      assert.equal(s.label, r.label);
      assertTipAt(s, readCsv(path.join(runs.compare.dir, 'runs', r.label, r.group, 'timeseries.csv')), r.label);
    }
    await page.selectOption('#run', 'PID');
    await page.waitForFunction(() => window.cdcrViewer.state.label === 'PID');
    assert.deepEqual(problems, []);
    await page.close();
  });
});

describe('cdcr view on bad input', () => {
  it('a missing folder, a folder without a run, a run without geometry.json, a bad cell: exit 2, a message, nothing written', async () => {
    const bad = (name) => path.join(TMP, 'bad', name);
    const copyRun = (name) => {
      fs.mkdirSync(bad(name), { recursive: true });
      for (const f of ['timeseries.csv', 'geometry.json', 'summary.json']) fs.copyFileSync(path.join(runs.step.dir, f), path.join(bad(name), f));
      return bad(name);
    };
    fs.mkdirSync(bad('empty'), { recursive: true });
    fs.rmSync(path.join(copyRun('nogeometry'), 'geometry.json'));
    const cell = path.join(copyRun('badcell'), 'timeseries.csv');
    const lines = fs.readFileSync(cell, 'utf8').split('\n');
    lines[3] = lines[3].replace(/^([^,]*),[^,]*/, '$1,abc');
    fs.writeFileSync(cell, lines.join('\n'));
    const cases = [['nowhere', /nowhere: not a folder/], ['empty', /no run here/], ['nogeometry', /geometry\.json: missing/],
                   ['badcell', /timeseries\.csv:4: column theta1: 'abc' is not a number/]];
    await Promise.all(cases.map(async ([name, pattern]) => {
      const out = path.join(TMP, 'bad', `${name}.html`);
      const r = await cdcr('view', bad(name), '--out', out);
      assert.equal(r.code, 2, `exit code for ${name}: ${r.err}`);
      assert.match(r.err, pattern);
      assert.ok(!fs.existsSync(out), `${name}: nothing written`);
    }));
  });
});
