// The page's style sheet (inlined with the script).
export const STYLE = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; background: #fff; }
#cdcr-viewer { display: flex; flex-direction: column; height: 100vh; }
.top { display: flex; gap: 18px; align-items: center; padding: 6px 10px; border-bottom: 1px solid #ddd; flex-wrap: wrap; }
.title b { font-size: 15px; }
.legend { display: flex; align-items: center; gap: 4px; margin-left: auto; }
.legend .bar { display: inline-block; width: 120px; height: 10px; border: 1px solid #999; }
.legend .note { color: #666; }
.main { flex: 1; display: flex; min-height: 0; }
.scene { flex: 3; position: relative; min-width: 0; }
.scene canvas { display: block; }
.plots { flex: 2; display: flex; flex-direction: column; min-width: 260px; border-left: 1px solid #ddd; }
.plot { flex: 1; display: flex; flex-direction: column; min-height: 110px; }
.plot-head { display: flex; flex-wrap: wrap; gap: 2px 12px; padding: 4px 10px 0 58px; font-size: 12px; }
.plot-area { flex: 1; position: relative; min-height: 70px; }
.plot-area canvas { position: absolute; left: 0; top: 0; }
.plot-area canvas:last-of-type { cursor: crosshair; }
.readout { margin-left: auto; font: 11px monospace; }
.controls { display: flex; gap: 8px; align-items: center; padding: 6px 10px; border-top: 1px solid #ddd; }
.controls input[type=range] { flex: 1; }
.controls .time { font-family: monospace; min-width: 15em; }
.error { color: #b00; padding: 8px; white-space: pre-wrap; }
`;
