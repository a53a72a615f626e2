// Poses from a CSV (e.g. stroke final wrist poses) coloured by a chosen column: one colour per
// category, or the ramp over the column's range for numbers.
import { categoryColour, cssOf, rampColour, rampCss } from './colours.js';
import { glyphLines } from './glyphs.js';

export function posesLayer(poses) {
  const order = poses.values.map((_, i) => i);
  let colours;
  let legend;
  if (poses.kind === 'category') {
    // Integer labels (cluster, component) keep their own colour, the one the density's components use.
    const key = (i) => (/^-?\d+$/.test(poses.labels[i]) ? Number(poses.labels[i]) : i);
    colours = poses.values.map((v) => categoryColour(key(v)));
    legend = poses.labels.map((l, i) => ({ colour: cssOf(categoryColour(key(i))), text: `${poses.column} ${l}` }));
  } else {
    const lo = poses.values.reduce((a, v) => Math.min(a, v), Infinity);
    const hi = poses.values.reduce((a, v) => Math.max(a, v), -Infinity);
    colours = poses.values.map((v) => rampColour(hi > lo ? (v - lo) / (hi - lo) : 1));
    legend = [{ ramp: rampCss(), text: `${poses.column} ${lo.toPrecision(3)} … ${hi.toPrecision(3)}` }];
  }
  return {
    name: 'poses',
    label: `poses (${order.length}) by ${poses.column}`,
    object: glyphLines(poses, order, colours, 1.2),
    legend,
  };
}
