// The scene: robot links, obstacles and the object as flat-shaded meshes. Robot links are
// exported in their own frames and posed with setRobotPose(); the rest is in the world frame.
import { BufferAttribute, BufferGeometry, Color, Group, Matrix4, Mesh, MeshLambertMaterial } from 'three';
import { matrixOf7 } from './poses.js';

const HIGHLIGHT = '#e31a1c';

function bodyMesh(body) {
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(new Float32Array(body.positions), 3));
  g.setIndex(body.indices);
  const flat = g.toNonIndexed();
  flat.computeVertexNormals();
  const material = new MeshLambertMaterial({ color: new Color(body.highlight ? HIGHLIGHT : body.colour) });
  const mesh = new Mesh(flat, material);
  mesh.name = body.name;
  return mesh;
}

export class SceneLayer {
  constructor(scene) {
    this.robot = new Group();
    this.world = new Group();
    this.links = [];
    for (const body of scene.bodies) {
      const mesh = bodyMesh(body);
      if (body.link !== undefined) {
        mesh.matrixAutoUpdate = false;
        this.links[body.link] = mesh;
        this.robot.add(mesh);
      } else {
        this.world.add(mesh);
        if (body.part === 'object') this.object = mesh;
      }
    }
    this.setRobotPose(scene.robot_pose);
    this.parts = partLegend(scene.bodies);
  }

  // poses: 7 numbers per robot link (x, y, z, qw, qx, qy, qz), world frame.
  setRobotPose(poses) {
    this.links.forEach((mesh, i) => {
      mesh.matrix.copy(matrixOf7(poses, 7 * i));
      mesh.matrixWorldNeedsUpdate = true;
    });
  }

  linkMatrix(i) {
    return new Matrix4().copy(this.links[i].matrix);
  }
}

function partLegend(bodies) {
  const seen = new Map();
  for (const b of bodies) if (!seen.has(b.part)) seen.set(b.part, b.colour);
  return [...seen].map(([part, colour]) => ({ colour, text: part }));
}
