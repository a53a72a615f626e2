// The page's style sheet, injected at start so that the bundle is the only asset.
const CSS = `
html, body { margin: 0; height: 100%; font: 13px/1.35 system-ui, sans-serif; color: #222; }
#garrt-view { position: fixed; inset: 0; }
#garrt-panel { position: fixed; top: 8px; left: 8px; width: 300px; max-height: calc(100% - 16px);
  overflow: auto; background: rgba(255,255,255,0.92); border: 1px solid #ccd; border-radius: 6px; padding: 8px 10px; }
#garrt-panel h1 { font-size: 15px; margin: 0 0 2px; }
#garrt-panel .sub { color: #555; margin-bottom: 6px; }
#garrt-panel section { border-top: 1px solid #e2e4e8; padding-top: 6px; margin-top: 6px; }
#garrt-panel label { display: block; }
#garrt-panel input[type=range], #garrt-panel select { width: 100%; }
.swatch { display: inline-block; width: 11px; height: 11px; margin-right: 5px; vertical-align: -1px; border: 1px solid #0003; }
.ramp { display: inline-block; width: 60px; height: 11px; margin-right: 5px; vertical-align: -1px; }
#scale-bar { position: fixed; right: 12px; bottom: 12px; background: rgba(255,255,255,0.85); padding: 3px 6px; border-radius: 4px; }
#scale-bar .bar { height: 6px; border: 2px solid #222; border-top: none; margin-bottom: 2px; }
`;

export function injectStyle() {
  const style = document.createElement('style');
  style.textContent = CSS;
  document.head.appendChild(style);
}
