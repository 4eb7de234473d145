// Decoding the page's data (written by python/cdcr/viewer.py; encodings in docs/viewer.md):
// base64 of zlib streams holding little-endian float64 columns, int32 positions (multiples
// of a power-of-two unit in metres) and int16 unit quaternions (x, y, z, w) / 32767.

function base64Bytes(text) {
  const bin = atob(text);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

async function inflate(text) {
  const stream = new Blob([base64Bytes(text)]).stream().pipeThrough(new DecompressionStream('deflate'));
  return new Uint8Array(await new Response(stream).arrayBuffer());
}

export async function float64(text) {
  const b = await inflate(text);
  return new Float64Array(b.buffer, b.byteOffset, b.byteLength / 8);
}

// The frames of one run: positions [m] (frames x nodes x 3, float64) and quaternions
// (frames x nodes x 4, normalised).
export async function frames(f) {
  const ib = await inflate(f.positions);
  const ints = new Int32Array(ib.buffer, ib.byteOffset, ib.byteLength / 4);
  if (ints.length !== f.count * f.nodes * 3) throw new Error(`frames: ${ints.length} positions for ${f.count} x ${f.nodes} nodes`);
  const pos = new Float64Array(ints.length);
  for (let i = 0; i < ints.length; i++) pos[i] = ints[i] * f.unit;  // exact: unit is a power of two
  const qb = await inflate(f.quaternions);
  const shorts = new Int16Array(qb.buffer, qb.byteOffset, qb.byteLength / 2);
  const quat = new Float64Array(shorts.length);
  for (let i = 0; i < shorts.length; i += 4) {
    const x = shorts[i], y = shorts[i + 1], z = shorts[i + 2], w = shorts[i + 3];
    const n = Math.hypot(x, y, z, w) || 1;
    quat[i] = x / n; quat[i + 1] = y / n; quat[i + 2] = z / n; quat[i + 3] = w / n;
  }
  return { count: f.count, nodes: f.nodes, pos, quat };
}

// A run ready to draw: every column, the x values of the frames and the frames.
export async function decodeRun(meta) {
  const cols = {};
  for (const [name, text] of Object.entries(meta.columns)) cols[name] = await float64(text);
  const x = cols[meta.x];
  const fs = await float64(meta.frame_samples);
  const frameSamples = Int32Array.from(fs);
  const frameX = Float64Array.from(frameSamples, (i) => x[i]);
  const fr = await frames(meta.frames);
  if (fr.count !== frameSamples.length) throw new Error(`run ${meta.label}: ${fr.count} frames for ${frameSamples.length} frame samples`);
  const run = { meta, cols, x, frameSamples, frameX, frames: fr };
  if (meta.workspace) run.workspace = await float64(meta.workspace);
  return run;
}

// Index of the frame whose x is nearest to `value` (x increasing).
export function nearestFrame(frameX, value) {
  let lo = 0, hi = frameX.length - 1;
  if (value <= frameX[0]) return 0;
  if (value >= frameX[hi]) return hi;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (frameX[mid] <= value) lo = mid; else hi = mid;
  }
  return value - frameX[lo] <= frameX[hi] - value ? lo : hi;
}

// Index of the last frame with x <= value (for playback).
export function frameAtOrBefore(frameX, value) {
  let lo = 0, hi = frameX.length - 1;
  if (value >= frameX[hi]) return hi;
  if (value <= frameX[0]) return 0;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (frameX[mid] <= value) lo = mid; else hi = mid;
  }
  return lo;
}
