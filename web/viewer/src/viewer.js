// The 3-D view: WebGL renderer, a z-up perspective camera with orbit controls, lights, a 10 cm
// floor grid, rendering on demand, and the metres per pixel that the scale bar needs.
import {
  AmbientLight, Box3, Color, DirectionalLight, GridHelper, PerspectiveCamera, Scene, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export class Viewer {
  constructor(container, onChange) {
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.appendChild(this.renderer.domElement);
    this.scene = new Scene();
    this.scene.background = new Color('#f4f5f7');
    this.camera = new PerspectiveCamera(40, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener('change', () => this.requestRender());
    this.onChange = onChange;
    this.pending = false;
    this.frames = 0;
    this.addLightsAndGrid();
    window.addEventListener('resize', () => this.resize());
  }

  addLightsAndGrid() {
    this.scene.add(new AmbientLight(0xffffff, 1.2));
    const key = new DirectionalLight(0xffffff, 2.0);
    key.position.set(2, -3, 4);
    this.scene.add(key);
    const fill = new DirectionalLight(0xffffff, 0.6);
    fill.position.set(-3, 2, 1);
    this.scene.add(fill);
    this.grid = new GridHelper(4, 40, 0x9aa0a6, 0xd0d4d9);
    this.grid.rotation.x = Math.PI / 2;  // the xz-plane grid onto z = 0
    this.scene.add(this.grid);
  }

  add(object) {
    this.scene.add(object);
  }

  // The view of the bounding box of `objects` from the front right, above.
  static framing(objects, fov) {
    const box = new Box3();
    for (const o of objects) box.expandByObject(o);
    if (box.isEmpty()) box.set(new Vector3(-0.5, -0.5, 0), new Vector3(0.5, 0.5, 1));
    const centre = box.getCenter(new Vector3());
    const radius = Math.max(0.05, box.getSize(new Vector3()).length() / 2);
    const distance = radius / Math.sin((fov * Math.PI) / 360);
    const dir = new Vector3(1.0, -1.3, 0.8).normalize();
    return { target: centre.clone(), position: centre.clone().addScaledVector(dir, distance), distance };
  }

  // Makes the view of `objects` the home view (Reset view) and shows it.
  fit(objects) {
    this.home = Viewer.framing(objects, this.camera.fov);
    this.show(this.home);
  }

  // Shows `objects` without changing the home view.
  focus(objects) {
    const view = Viewer.framing(objects, this.camera.fov);
    view.position.sub(view.target).multiplyScalar(1.4).add(view.target);
    view.distance *= 1.4;
    this.show(view);
  }

  show(view) {
    this.controls.target.copy(view.target);
    this.camera.position.copy(view.position);
    this.camera.near = view.distance / 100;
    this.camera.far = view.distance * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.requestRender();
  }

  // Turns the camera by `degrees` about the vertical through the orbit target.
  orbit(degrees) {
    const a = (degrees * Math.PI) / 180;
    const offset = this.camera.position.clone().sub(this.controls.target);
    offset.applyAxisAngle(new Vector3(0, 0, 1), a);
    this.camera.position.copy(this.controls.target).add(offset);
    this.controls.update();
    this.requestRender();
  }

  resetView() {
    this.show(this.home);
  }

  resize() {
    const el = this.renderer.domElement.parentElement;
    this.renderer.setSize(el.clientWidth, el.clientHeight);
    this.camera.aspect = el.clientWidth / Math.max(1, el.clientHeight);
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }

  // Metres per CSS pixel at the orbit target's distance.
  metresPerPixel() {
    const d = this.camera.position.distanceTo(this.controls.target);
    const h = this.renderer.domElement.clientHeight || 1;
    return (2 * d * Math.tan((this.camera.fov * Math.PI) / 360)) / h;
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderNow();
    });
  }

  renderNow() {
    this.renderer.render(this.scene, this.camera);
    this.frames += 1;
    if (this.onChange) this.onChange();
  }
}
