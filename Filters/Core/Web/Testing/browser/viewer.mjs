// Loads every glb of /__list with three.js, frames them in a row, renders once and POSTs the
// result (loaded files, errors, the canvas as PNG) to /__report; or, with ?mode=tileset, walks
// tileset.json (see tilesetMode()).
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { DRACOLoader } from 'three/addons/loaders/DRACOLoader.js';

const report = async (body) => {
  await fetch('/__report', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body) });
};

// The renderer (800 x 600, kept for the screenshot), a lit scene and a glTF loader with Draco.
function setup() {
  const renderer = new THREE.WebGLRenderer({ antialias: false, preserveDrawingBuffer: true });
  renderer.setSize(800, 600);
  document.body.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xdfe7f0);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x303030, 0.9));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(1, 2, 1.5);
  scene.add(sun);
  const draco = new DRACOLoader();
  draco.setDecoderPath('/three/examples/jsm/libs/draco/');
  const loader = new GLTFLoader();
  loader.setDRACOLoader(draco);
  return { renderer, scene, loader };
}

// Tileset mode (viewer.html?mode=tileset): tileset.json, then the root's content drawn once (the
// time from the page's start to that first frame is reported as rootMs: what a viewer needs to
// show the district at all), then every tile's content; the leaves are drawn in place.
async function tilesetMode() {
  const t0 = performance.now();
  const { renderer, scene, loader } = setup();
  const tRenderer = performance.now() - t0;
  const tileset = await (await fetch('/files/tileset.json')).json();
  const tJson = performance.now() - t0;
  const frame = (object) => {
    // The glbs share one local frame (origin in the root transform): no per-file centring.
    const box = new THREE.Box3().setFromObject(object);
    const size = box.getSize(new THREE.Vector3()), centre = box.getCenter(new THREE.Vector3());
    const r = 0.5 * Math.max(size.x, size.y, size.z, 1e-9);
    const camera = new THREE.PerspectiveCamera(35, 800 / 600, r * 0.01, r * 100);
    camera.position.set(centre.x + 1.2 * r, centre.y + 2.2 * r, centre.z + 2.6 * r);
    camera.lookAt(centre);
    return camera;
  };
  const loaded = [];
  const count = (object) => {
    let triangles = 0;
    object.traverse((o) => { if (o.isMesh) triangles += o.geometry.index ? o.geometry.index.count / 3 : o.geometry.attributes.position.count / 3; });
    return triangles;
  };
  const rootGltf = await loader.loadAsync('/files/' + tileset.root.content.uri);
  const tGlb = performance.now() - t0;
  scene.add(rootGltf.scene);
  renderer.render(scene, frame(rootGltf.scene));
  renderer.getContext().finish();
  const rootMs = performance.now() - t0;
  const rootBox = new THREE.Box3().setFromObject(rootGltf.scene).getSize(new THREE.Vector3());
  loaded.push({ name: tileset.root.content.uri, triangles: count(rootGltf.scene), size: [rootBox.x, rootBox.y, rootBox.z] });
  scene.remove(rootGltf.scene);
  const leaves = new THREE.Group();
  const walk = async (tile, isRoot) => {
    if (!isRoot && tile.content) {
      try {
        const gltf = await loader.loadAsync('/files/' + tile.content.uri);
        const size = new THREE.Box3().setFromObject(gltf.scene).getSize(new THREE.Vector3());
        loaded.push({ name: tile.content.uri, triangles: count(gltf.scene), size: [size.x, size.y, size.z] });
        if (!tile.children || tile.children.length === 0) leaves.add(gltf.scene);
      } catch (e) {
        window.umErrors.push(`${tile.content.uri}: ${e && e.message ? e.message : e}`);
      }
    }
    for (const c of tile.children || []) await walk(c, false);
  };
  await walk(tileset.root, true);
  const allMs = performance.now() - t0;
  scene.add(leaves.children.length ? leaves : rootGltf.scene);
  renderer.render(scene, frame(leaves.children.length ? leaves : rootGltf.scene));
  const files = await (await fetch('/__list')).json();
  await report({ files, loaded, errors: window.umErrors, png: renderer.domElement.toDataURL('image/png'),
    renderer: renderer.getContext().getParameter(renderer.getContext().VERSION), rootMs, allMs,
    steps: { renderer: tRenderer, json: tJson, glb: tGlb } });
}

try {
  if (new URLSearchParams(location.search).get('mode') === 'tileset') {
    await tilesetMode();
  } else {
  const files = await (await fetch('/__list')).json();
  const { renderer, scene, loader } = setup();
  const loaded = [];
  let x = 0;
  for (const name of files) {
    try {
      const gltf = await loader.loadAsync('/files/' + name);
      const object = gltf.scene;
      // Each file at its own real-world offset: centre it, then place it in the row.
      const box = new THREE.Box3().setFromObject(object);
      const size = box.getSize(new THREE.Vector3());
      const centre = box.getCenter(new THREE.Vector3());
      const s = 1 / Math.max(size.x, size.y, size.z, 1e-9);
      const holder = new THREE.Group();
      object.position.sub(centre);
      holder.add(object);
      holder.scale.setScalar(s);
      holder.position.set(x, 0, 0);
      x += 1.2;
      scene.add(holder);
      let triangles = 0;
      object.traverse((o) => { if (o.isMesh) triangles += o.geometry.index ? o.geometry.index.count / 3 : o.geometry.attributes.position.count / 3; });
      loaded.push({ name, triangles, size: [size.x, size.y, size.z] });
    } catch (e) {
      window.umErrors.push(`${name}: ${e && e.message ? e.message : e}`);
    }
  }
  const camera = new THREE.PerspectiveCamera(35, 800 / 600, 0.01, 1000);
  const mid = Math.max(0, x - 1.2) / 2;
  const distance = Math.max(2.2, x * 0.9);
  camera.position.set(mid, 0.7 * distance, 0.9 * distance);
  camera.lookAt(mid, 0, 0);
  renderer.render(scene, camera);
  await report({ files, loaded, errors: window.umErrors, png: renderer.domElement.toDataURL('image/png'),
    renderer: renderer.getContext().getParameter(renderer.getContext().VERSION) });
  }
} catch (e) {
  window.umErrors.push('viewer: ' + (e && e.stack ? e.stack : e));
  await report({ files: [], loaded: [], errors: window.umErrors, png: null });
}
