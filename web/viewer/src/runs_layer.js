// Planned runs: the robot animated along the selected run (link poses exported at every couple of
// degrees of joint motion, interpolated between), its TCP trace and its goal grasp.
import {
  Color, CurvePath, Group, LineCurve3, Mesh, MeshLambertMaterial, Quaternion, SphereGeometry, TubeGeometry, Vector3,
} from 'three';
import { glyphLines } from './glyphs.js';

const TRACE = new Color('#d95f02');
const GOAL = new Color('#e7298a');

// Link poses (7 per link) of `run` at progress t in [0, 1].
export function posesAt(run, t) {
  const times = run.t;
  let k = 0;
  while (k + 2 < times.length && times[k + 1] < t) ++k;
  const a = run.poses[k];
  const b = run.poses[Math.min(k + 1, times.length - 1)];
  const span = times[Math.min(k + 1, times.length - 1)] - times[k];
  const u = span > 0 ? Math.min(1, Math.max(0, (t - times[k]) / span)) : 0;
  const out = new Array(a.length);
  const qa = new Quaternion();
  const qb = new Quaternion();
  for (let i = 0; i < a.length; i += 7) {
    for (let j = 0; j < 3; ++j) out[i + j] = a[i + j] + u * (b[i + j] - a[i + j]);
    qa.set(a[i + 4], a[i + 5], a[i + 6], a[i + 3]);
    qb.set(b[i + 4], b[i + 5], b[i + 6], b[i + 3]);
    qa.slerp(qb, u);
    out[i + 3] = qa.w;
    out[i + 4] = qa.x;
    out[i + 5] = qa.y;
    out[i + 6] = qa.z;
  }
  return out;
}

const TRACE_RADIUS = 0.003;  // m

// The TCP trace as a thin tube along the exported TCP positions.
function traceTube(run) {
  const path = new CurvePath();
  const p = run.tcp;
  for (let i = 3; i + 2 < p.length; i += 3) {
    const a = new Vector3(p[i - 3], p[i - 2], p[i - 1]);
    const b = new Vector3(p[i], p[i + 1], p[i + 2]);
    if (a.distanceTo(b) > 1e-6) path.add(new LineCurve3(a, b));
  }
  if (!path.curves.length) return new Group();
  const g = new TubeGeometry(path, Math.max(8, 2 * path.curves.length), TRACE_RADIUS, 6, false);
  return new Mesh(g, new MeshLambertMaterial({ color: TRACE }));
}

function goalGlyph(run) {
  const set = { positions: run.goal.slice(0, 3), orientations: run.goal.slice(3, 7) };
  return glyphLines(set, [0], [GOAL], 2.0);
}

// A sphere at the goal TCP position, visible while the gripper is elsewhere.
function goalMarker(run) {
  const m = new Mesh(new SphereGeometry(0.008, 16, 12), new MeshLambertMaterial({ color: GOAL }));
  m.position.set(run.goal[0], run.goal[1], run.goal[2]);
  return m;
}

export function runDescription(run) {
  const grade = Number.isFinite(run.grade_map) ? run.grade_map.toFixed(2) : '–';
  const time = Number.isFinite(run.time_s) ? `${(run.time_s * 1000).toFixed(1)} ms` : '–';
  return `run ${run.run}: ${run.status}, ${time}, grade ${grade}${run.grasp_type ? ' (' + run.grasp_type + ')' : ''}`;
}

export class RunsLayer {
  constructor(runs) {
    this.runs = runs.items;
    this.trace = new Group();
    this.goal = new Group();
    this.index = 0;
    this.time = 1;
  }

  select(i) {
    this.index = i;
    this.trace.clear();
    this.goal.clear();
    const run = this.runs[i];
    if (run.tcp.length >= 6) this.trace.add(traceTube(run));
    if (run.goal) this.goal.add(goalGlyph(run), goalMarker(run));
  }

  current() {
    return this.runs[this.index];
  }

  // Link poses of the selected run at progress t, or null for a run without a path.
  posesAt(t) {
    this.time = t;
    const run = this.current();
    return run.poses.length ? posesAt(run, t) : null;
  }

  layers() {
    return [
      { name: 'trace', label: 'TCP trace', object: this.trace, legend: [{ colour: '#' + TRACE.getHexString(), text: 'TCP trace of the run' }] },
      { name: 'goal', label: 'goal grasp', object: this.goal, legend: [{ colour: '#' + GOAL.getHexString(), text: 'goal grasp (final TCP pose)' }] },
    ];
  }
}
