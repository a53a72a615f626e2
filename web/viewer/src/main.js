// garrt viewer: reads the data the C++ exporter embedded in the page (<script id="garrt-data">)
// and shows it. window.garrtView reports readiness and the time to the first frame.
import { densityLayers } from './density_layer.js';
import { graspmapLayer } from './graspmap_layer.js';
import { posesLayer } from './poses_layer.js';
import { RunsLayer, runDescription } from './runs_layer.js';
import { SceneLayer } from './scene_layer.js';
import { injectStyle } from './style.js';
import { addLayerToggles, addLegend, addRunControls, addThreshold, buildPanel, scaleBar } from './ui.js';
import { Viewer } from './viewer.js';

const PLAY_SECONDS = 4;
// The layers around the object, which "Zoom to object" frames.
const OBJECT_LAYERS = ['samples', 'ellipsoids', 'graspmap', 'poses'];

function readData() {
  const node = document.getElementById('garrt-data');
  if (!node) throw new Error('garrt viewer: no <script id="garrt-data"> in the page');
  const data = JSON.parse(node.textContent);
  if (data.format !== 'garrt-view' || data.version !== 1) throw new Error('garrt viewer: not garrt-view data version 1');
  return data;
}

function sceneLayers(data, state) {
  if (!data.scene) return [];
  state.scene = new SceneLayer(data.scene);
  const world = { name: 'scene', label: 'obstacles and object', object: state.scene.world, legend: state.scene.parts };
  if (!state.scene.links.length) return [world];
  return [{ name: 'robot', label: 'robot', object: state.scene.robot }, world];
}

function dataLayers(data, state) {
  const layers = [];
  if (data.density) layers.push(...densityLayers(data.density));
  if (data.graspmap) {
    state.graspmap = graspmapLayer(data.graspmap);
    layers.push(state.graspmap);
  }
  if (data.poses) layers.push(posesLayer(data.poses));
  if (data.runs && data.runs.items.length) {
    state.runs = new RunsLayer(data.runs);
    layers.push(...state.runs.layers());
  }
  return layers;
}

function wireRuns(panel, state, viewer) {
  const runs = state.runs;
  let playing = null;
  const scrub = (t) => {
    const poses = runs.posesAt(t);
    if (poses && state.scene) state.scene.setRobotPose(poses);
    viewer.requestRender();
  };
  const controls = addRunControls(panel, runs.runs, runDescription, {
    select: (i) => {
      runs.select(i);
      controls.info.textContent = runDescription(runs.current());
      scrub(Number(controls.timeline.value) / 1000);
    },
    scrub,
    play: () => {
      if (playing) cancelAnimationFrame(playing);
      const start = performance.now();
      const step = (now) => {
        const t = Math.min(1, (now - start) / (PLAY_SECONDS * 1000));
        controls.timeline.value = String(Math.round(t * 1000));
        scrub(t);
        playing = t < 1 ? requestAnimationFrame(step) : null;
      };
      playing = requestAnimationFrame(step);
    },
  });
  const first = Math.max(0, runs.runs.findIndex((r) => r.success));
  controls.select.value = String(first);
  controls.select.dispatchEvent(new Event('change'));
}

function start() {
  injectStyle();
  const data = readData();
  const container = document.createElement('div');
  container.id = 'garrt-view';
  document.body.appendChild(container);
  const { panel, reset, focus } = buildPanel(data);
  const updateScale = scaleBar();
  const api = { ready: false, firstFrameMs: null, layers: [] };
  window.garrtView = api;
  const viewer = new Viewer(container, () => {
    updateScale(viewer.metresPerPixel());
    if (api.firstFrameMs === null) requestAnimationFrame(() => { api.firstFrameMs = performance.now(); api.ready = true; });
  });
  const state = {};
  const layers = [...sceneLayers(data, state), ...dataLayers(data, state)];
  for (const l of layers) viewer.add(l.object);
  api.layers = layers.map((l) => l.name);
  addLayerToggles(panel, layers, (layer, on) => { layer.object.visible = on; viewer.requestRender(); });
  if (state.runs) wireRuns(panel, state, viewer);
  if (state.graspmap) addThreshold(panel, (t) => { const n = state.graspmap.setThreshold(t); viewer.requestRender(); return `grade ≥ ${t.toFixed(2)}: ${n} grasps`; });
  addLegend(panel, [...layers.flatMap((l) => l.legend || []), { colour: '#d0d4d9', text: 'floor grid (z = 0): 10 cm squares' }]);
  api.orbit = (degrees) => viewer.orbit(degrees);
  reset.addEventListener('click', () => viewer.resetView());
  const near = layers.filter((l) => OBJECT_LAYERS.includes(l.name)).map((l) => l.object);
  if (state.scene && state.scene.object) near.push(state.scene.object);
  focus.addEventListener('click', () => viewer.focus(near.length ? near : layers.map((l) => l.object)));
  viewer.resize();
  viewer.fit(layers.map((l) => l.object));
}

start();
