// A density: samples as gripper glyphs coloured by component, each component's mean frame and
// its 1σ and 2σ position ellipsoids.
import { DoubleSide, Group, Matrix4, Mesh, MeshBasicMaterial, SphereGeometry } from 'three';
import { categoryColour, cssOf } from './colours.js';
import { frameLines } from './frames.js';
import { glyphLines } from './glyphs.js';
import { matrixOf7 } from './poses.js';

const SPHERE = new SphereGeometry(1, 20, 14);

// The ellipsoid of `sigmas` standard deviations: the unit sphere through the axes matrix
// (columns √λᵢ vᵢ, world frame, m) and moved to the mean.
function ellipsoid(c, sigmas, colour, opacity) {
  const a = c.axes;
  const m = new Matrix4().set(
    a[0] * sigmas, a[3] * sigmas, a[6] * sigmas, c.position[0],
    a[1] * sigmas, a[4] * sigmas, a[7] * sigmas, c.position[1],
    a[2] * sigmas, a[5] * sigmas, a[8] * sigmas, c.position[2],
    0, 0, 0, 1);
  const mat = new MeshBasicMaterial({ color: colour, transparent: true, opacity, depthWrite: false, side: DoubleSide });
  const mesh = new Mesh(SPHERE, mat);
  mesh.matrixAutoUpdate = false;
  mesh.matrix.copy(m);
  return mesh;
}

export function densityLayers(density) {
  const comps = density.components;
  const samples = density.samples;
  const order = samples.component.map((_, i) => i);
  const glyphs = glyphLines(samples, order, samples.component.map((j) => categoryColour(j)));
  const ellipsoids = new Group();
  comps.forEach((c, j) => {
    ellipsoids.add(ellipsoid(c, 2, categoryColour(j), 0.2));
    ellipsoids.add(ellipsoid(c, 1, categoryColour(j), 0.45));
  });
  const means = frameLines(comps.map((c) => matrixOf7([...c.position, ...c.orientation])), 0.04);
  const legend = comps.map((c, j) => ({
    colour: cssOf(categoryColour(j)),
    text: `component ${j}: weight ${c.weight.toFixed(3)}, κ ${c.kappa.toPrecision(3)}`,
  }));
  const layers = [
    { name: 'ellipsoids', label: 'component 1σ / 2σ ellipsoids', object: ellipsoids, legend },
    { name: 'means', label: 'component mean frames', object: means },
  ];
  if (order.length) layers.unshift({ name: 'samples', label: `density samples (${order.length})`, object: glyphs });
  return layers;
}
