// Colour scales shared by the layers: a categorical palette and a continuous ramp.
import { Color } from 'three';

// Ten well-separated hues (components, clusters, groups).
const CATEGORICAL = ['#1b9e77', '#d95f02', '#7570b3', '#e7298a', '#66a61e',
  '#e6ab02', '#a6761d', '#1f78b4', '#b15928', '#6a3d9a'];

export function categoryColour(i) {
  return new Color(CATEGORICAL[((i % CATEGORICAL.length) + CATEGORICAL.length) % CATEGORICAL.length]);
}

// Red (0) through amber to green (1): grades and other values scaled to [0, 1].
const RAMP = [[0, '#d7301f'], [0.5, '#fdae61'], [0.75, '#d9ef8b'], [1, '#1a9850']];

export function rampColour(u) {
  const t = Math.min(1, Math.max(0, Number.isFinite(u) ? u : 0));
  for (let i = 1; i < RAMP.length; ++i) {
    if (t <= RAMP[i][0]) {
      const [t0, c0] = RAMP[i - 1];
      const [t1, c1] = RAMP[i];
      return new Color(c0).lerp(new Color(c1), (t - t0) / (t1 - t0));
    }
  }
  return new Color(RAMP[RAMP.length - 1][1]);
}

// CSS gradient of the ramp, for legends.
export function rampCss() {
  return 'linear-gradient(to right, ' + RAMP.map(([t, c]) => `${c} ${t * 100}%`).join(', ') + ')';
}

export function cssOf(colour) {
  return '#' + colour.getHexString();
}
