// A graspability map: grasps as glyphs coloured by grade, those below a threshold hidden.
import { rampColour, rampCss } from './colours.js';
import { VERTICES_PER_GLYPH, glyphLines } from './glyphs.js';

export function graspmapLayer(map) {
  const order = map.grade.map((_, i) => i).sort((a, b) => map.grade[b] - map.grade[a]);
  const lines = glyphLines(map, order, order.map((i) => rampColour(map.grade[i])), 0.8);
  const sorted = order.map((i) => map.grade[i]);
  const setThreshold = (t) => {
    let n = 0;
    while (n < sorted.length && sorted[n] >= t) ++n;
    lines.geometry.setDrawRange(0, n * VERTICES_PER_GLYPH);
    return n;
  };
  return {
    name: 'graspmap',
    label: `graspability map (${order.length} grasps)`,
    object: lines,
    legend: [{ ramp: rampCss(), text: 'grade 0 … 1' }],
    setThreshold,
  };
}
