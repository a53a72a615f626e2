// The control panel: title, reset view, a checkbox per layer, the run selector and timeline,
// the grade threshold, the legend; and the scale bar.
const NICE = [1, 2, 5];

function el(tag, attrs = {}, text = '') {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text) e.textContent = text;
  return e;
}

function section(panel, title) {
  const s = el('section');
  if (title) s.appendChild(el('b', {}, title));
  panel.appendChild(s);
  return s;
}

export function buildPanel(data) {
  const panel = el('div', { id: 'garrt-panel' });
  panel.appendChild(el('h1', {}, data.title));
  if (data.subtitle) panel.appendChild(el('div', { class: 'sub' }, data.subtitle));
  const reset = el('button', { id: 'reset-view' }, 'Reset view');
  const focus = el('button', { id: 'focus-object' }, 'Zoom to object');
  panel.append(reset, ' ', focus);
  document.body.appendChild(panel);
  return { panel, reset, focus };
}

export function addLayerToggles(panel, layers, onToggle) {
  const s = section(panel, 'Layers');
  for (const layer of layers) {
    const label = el('label');
    const box = el('input', { type: 'checkbox', id: `layer-${layer.name}` });
    box.checked = layer.object.visible;
    box.addEventListener('change', () => onToggle(layer, box.checked));
    label.append(box, ` ${layer.label}`);
    s.appendChild(label);
  }
}

export function addRunControls(panel, runs, describe, handlers) {
  const s = section(panel, 'Runs');
  const select = el('select', { id: 'run-select' });
  runs.forEach((r, i) => select.appendChild(el('option', { value: String(i) }, describe(r))));
  const play = el('button', { id: 'play' }, 'Play');
  const timeline = el('input', { type: 'range', id: 'timeline', min: '0', max: '1000', value: '1000' });
  const info = el('div', { id: 'run-info' });
  s.append(select, play, timeline, info);
  select.addEventListener('change', () => handlers.select(Number(select.value)));
  timeline.addEventListener('input', () => handlers.scrub(Number(timeline.value) / 1000));
  play.addEventListener('click', () => handlers.play());
  return { select, timeline, info };
}

export function addThreshold(panel, onChange) {
  const s = section(panel, 'Grasp grade threshold');
  const slider = el('input', { type: 'range', id: 'grade-threshold', min: '0', max: '100', value: '0' });
  const value = el('div', { id: 'threshold-value' });
  slider.addEventListener('input', () => {
    value.textContent = onChange(Number(slider.value) / 100);
  });
  s.append(slider, value);
  value.textContent = onChange(0);
}

export function addLegend(panel, entries) {
  const s = section(panel, 'Legend');
  s.id = 'legend';
  for (const e of entries) {
    const row = el('div');
    const mark = e.ramp ? el('span', { class: 'ramp', style: `background:${e.ramp}` })
      : el('span', { class: 'swatch', style: `background:${e.colour}` });
    row.append(mark, e.text);
    s.appendChild(row);
  }
}

// Scale bar: the nice length (1, 2, 5 × 10^k m) closest to 120 px at the orbit target.
export function scaleBar() {
  const box = el('div', { id: 'scale-bar' });
  const bar = el('div', { class: 'bar' });
  const label = el('span');
  box.append(bar, label);
  document.body.appendChild(box);
  return (metresPerPixel) => {
    const want = 120 * metresPerPixel;
    const k = Math.floor(Math.log10(want));
    let best = NICE[0] * 10 ** k;
    for (const n of NICE) if (Math.abs(n * 10 ** k - want) < Math.abs(best - want)) best = n * 10 ** k;
    if (Math.abs(10 ** (k + 1) - want) < Math.abs(best - want)) best = 10 ** (k + 1);
    bar.style.width = `${best / metresPerPixel}px`;
    label.textContent = best >= 1 ? `${best} m` : best >= 0.01 ? `${Math.round(best * 100)} cm` : `${Math.round(best * 1000)} mm`;
  };
}
