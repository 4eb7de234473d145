// The tension colour scale (viridis, 0 N dark purple to the run's largest tension yellow).
const STOPS = [[0.267, 0.005, 0.329], [0.229, 0.322, 0.546], [0.128, 0.567, 0.551], [0.369, 0.789, 0.383], [0.993, 0.906, 0.144]];

export function tensionRgb(u) {
  const x = Math.min(Math.max(Number.isFinite(u) ? u : 0, 0), 1) * (STOPS.length - 1);
  const i = Math.min(Math.floor(x), STOPS.length - 2), f = x - i;
  return STOPS[i].map((a, j) => a + f * (STOPS[i + 1][j] - a));
}

export function tensionColor(u, target) {
  const [r, g, b] = tensionRgb(u);
  return target.setRGB(r, g, b);
}

export function cssColor(u) {
  const [r, g, b] = tensionRgb(u);
  return `rgb(${Math.round(255 * r)},${Math.round(255 * g)},${Math.round(255 * b)})`;
}
