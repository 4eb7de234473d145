// How fast the page moves its scene: opens a viewer file in headless Chromium, shows N
// consecutive frames (placing the tube, sheets and cables, moving the plot cursors) and
// renders each, and prints the time per frame. A measurement, not a test:
//   node viewer/bench.mjs FILE.html [N]
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const [file, count = '600'] = process.argv.slice(2);
if (!file) { console.error('usage: node viewer/bench.mjs FILE.html [N]'); process.exit(2); }
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'cdcr-viewer-bench-'));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: process.env.CDCR_CHROMIUM || '/usr/bin/chromium', headless: true, viewport: { width: 1200, height: 760 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
try {
  const page = await browser.newPage();
  const t0 = Date.now();
  await page.goto(`file://${path.resolve(file)}`);
  await page.evaluate(() => window.cdcrViewer.ready);
  const load = Date.now() - t0;
  const r = await page.evaluate((n) => {
    const v = window.cdcrViewer, times = [];
    const frames = v.state.frames;
    for (let i = 0; i < n; i++) {
      const a = performance.now();
      v.setFrame(Math.floor(i * (frames - 1) / Math.max(n - 1, 1)));
      v.render();
      times.push(performance.now() - a);
    }
    times.sort((x, y) => x - y);
    return { frames, samples: v.state.samples, mean: times.reduce((s, x) => s + x, 0) / n, p95: times[Math.floor(0.95 * n)] };
  }, Number(count));
  const mb = fs.statSync(file).size / 1e6;
  console.log(`${path.basename(file)}: ${mb.toFixed(2)} MB, ${r.samples} samples, ${r.frames} frames; loaded in ${load} ms; ` +
              `frame update + render ${r.mean.toFixed(1)} ms mean, ${r.p95.toFixed(1)} ms 95th percentile over ${count} frames`);
} finally {
  await browser.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
