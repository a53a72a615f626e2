// Coordinate-frame markers (x red, y green, z blue) at poses.
import { BufferAttribute, BufferGeometry, LineBasicMaterial, LineSegments, Vector3 } from 'three';

const AXES = [[1, 0, 0], [0, 1, 0], [0, 0, 1]];
const AXIS_COLOURS = [[0.85, 0.1, 0.1], [0.1, 0.65, 0.1], [0.1, 0.25, 0.9]];

// One LineSegments with a frame of axis length `length` (m) at each matrix.
export function frameLines(matrices, length) {
  const pos = [];
  const col = [];
  const o = new Vector3();
  const e = new Vector3();
  for (const m of matrices) {
    o.set(0, 0, 0).applyMatrix4(m);
    AXES.forEach((a, i) => {
      e.set(a[0] * length, a[1] * length, a[2] * length).applyMatrix4(m);
      pos.push(o.x, o.y, o.z, e.x, e.y, e.z);
      col.push(...AXIS_COLOURS[i], ...AXIS_COLOURS[i]);
    });
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(new Float32Array(pos), 3));
  g.setAttribute('color', new BufferAttribute(new Float32Array(col), 3));
  return new LineSegments(g, new LineBasicMaterial({ vertexColors: true }));
}
