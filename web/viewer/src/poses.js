// Poses as the C++ exporter writes them: flat arrays of positions (x, y, z) and
// quaternions (w, x, y, z), world frame, metres.
import { Matrix4, Quaternion, Vector3 } from 'three';

export function poseCount(set) {
  return set.positions.length / 3;
}

export function position(set, i) {
  const p = set.positions;
  return new Vector3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
}

export function orientation(set, i) {
  const q = set.orientations;
  return new Quaternion(q[4 * i + 1], q[4 * i + 2], q[4 * i + 3], q[4 * i]).normalize();
}

// A pose [x, y, z, qw, qx, qy, qz] as a matrix.
export function matrixOf7(a, offset = 0) {
  const q = new Quaternion(a[offset + 4], a[offset + 5], a[offset + 6], a[offset + 3]).normalize();
  return new Matrix4().compose(new Vector3(a[offset], a[offset + 1], a[offset + 2]), q, new Vector3(1, 1, 1));
}

export function matrixOf(set, i) {
  return new Matrix4().compose(position(set, i), orientation(set, i), new Vector3(1, 1, 1));
}
