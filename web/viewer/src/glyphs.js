// Small two-jaw gripper glyphs at TCP poses: in the TCP frame the approach is +z and the jaws
// close along y (docs/robot.md), so a glyph is two fingers ending at the TCP, the palm behind
// them and a stem pointing back to the wrist.
import { BufferAttribute, BufferGeometry, LineBasicMaterial, LineSegments, Vector3 } from 'three';
import { matrixOf } from './poses.js';

const HALF_WIDTH = 0.012;  // m
const FINGER = 0.02;       // m
const STEM = 0.02;         // m

const SEGMENTS = [
  [[0, -HALF_WIDTH, 0], [0, -HALF_WIDTH, -FINGER]],
  [[0, HALF_WIDTH, 0], [0, HALF_WIDTH, -FINGER]],
  [[0, -HALF_WIDTH, -FINGER], [0, HALF_WIDTH, -FINGER]],
  [[0, 0, -FINGER], [0, 0, -FINGER - STEM]],
];
export const VERTICES_PER_GLYPH = 2 * SEGMENTS.length;

// One LineSegments for the poses `order` (indices into `set`), glyph k coloured colours[k],
// scaled by `scale`.
export function glyphLines(set, order, colours, scale = 1) {
  const n = order.length;
  const pos = new Float32Array(n * VERTICES_PER_GLYPH * 3);
  const col = new Float32Array(n * VERTICES_PER_GLYPH * 3);
  const v = new Vector3();
  let w = 0;
  order.forEach((i, k) => {
    const m = matrixOf(set, i);
    for (const seg of SEGMENTS) {
      for (const p of seg) {
        v.set(p[0] * scale, p[1] * scale, p[2] * scale).applyMatrix4(m);
        pos.set([v.x, v.y, v.z], 3 * w);
        col.set([colours[k].r, colours[k].g, colours[k].b], 3 * w);
        ++w;
      }
    }
  });
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(pos, 3));
  g.setAttribute('color', new BufferAttribute(col, 3));
  return new LineSegments(g, new LineBasicMaterial({ vertexColors: true }));
}
