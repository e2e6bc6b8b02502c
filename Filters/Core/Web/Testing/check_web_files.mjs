// Independent checks of the glb files and tilesets in a folder (ctest um_web_node, cli.export.*):
//  - Khronos gltf-validator on every .glb: no errors;
//  - draco3dgltf (Google's decoder) on every Draco glb listed in manifest.json: same counts as
//    the manifest, every decoded position within the tolerance of an expected one and back;
//  - every tileset.json: the official 3d-tiles-validator when it is installed, else our own
//    schema check (asset, errors not growing towards the leaves, boxes, children's boxes inside
//    their parent's, REPLACE/ADD, transform, content files exist) plus: each content's POSITION bounds (node transform, y-up -> z-up)
//    inside its tile's box.
//   node check_web_files.mjs <node_modules> <folder>
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const [modules, folder] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(modules), 'x.js'));
const validator = require('gltf-validator');
let failures = 0;
const fail = (msg) => { console.log('FAIL ' + msg); failures++; };

function parseGlb(bytes) {
  const dv = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (dv.getUint32(0, true) !== 0x46546c67) throw new Error('not a glb');
  const jsonLength = dv.getUint32(12, true);
  const json = JSON.parse(new TextDecoder().decode(bytes.subarray(20, 20 + jsonLength)));
  const binAt = 20 + jsonLength;
  const bin = binAt < bytes.length ? bytes.subarray(binAt + 8, binAt + 8 + dv.getUint32(binAt, true)) : null;
  return { json, bin };
}

// y-up glTF local -> z-up, through the node's scale and translation.
function toZUp(node, p) {
  const s = node.scale || [1, 1, 1], t = node.translation || [0, 0, 0];
  const g = [p[0] * s[0] + t[0], p[1] * s[1] + t[1], p[2] * s[2] + t[2]];
  return [g[0], -g[2], g[1]];
}

const glbs = fs.readdirSync(folder).filter((f) => f.endsWith('.glb')).sort();
if (glbs.length === 0) fail('no .glb in ' + folder);
for (const name of glbs) {
  const bytes = new Uint8Array(fs.readFileSync(path.join(folder, name)));
  const report = await validator.validateBytes(bytes, { uri: name, maxIssues: 50 });
  const i = report.issues;
  console.log(`${name}: gltf-validator ${report.validatorVersion}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos`);
  for (const m of i.messages) {
    if (m.severity <= 1) console.log(`  [${m.severity === 0 ? 'error' : 'warning'}] ${m.code} ${m.message} ${m.pointer || ''}`);
  }
  if (i.numErrors > 0) fail(`${name}: ${i.numErrors} validator errors`);
}

// Draco decode against the expected positions.
const manifestPath = path.join(folder, 'manifest.json');
if (fs.existsSync(manifestPath)) {
  const draco = await require('draco3dgltf').createDecoderModule({});
  for (const entry of JSON.parse(fs.readFileSync(manifestPath, 'utf8')).filter((e) => e.draco)) {
    const { json, bin } = parseGlb(new Uint8Array(fs.readFileSync(path.join(folder, entry.glb))));
    const ext = json.meshes[0].primitives[0].extensions.KHR_draco_mesh_compression;
    const view = json.bufferViews[ext.bufferView];
    const data = bin.subarray(view.byteOffset || 0, (view.byteOffset || 0) + view.byteLength);
    const decoder = new draco.Decoder();
    const mesh = new draco.Mesh();
    const status = decoder.DecodeArrayToMesh(data, data.length, mesh);
    if (!status.ok()) { fail(`${entry.glb}: draco3dgltf cannot decode: ${status.error_msg()}`); continue; }
    const att = decoder.GetAttributeByUniqueId(mesh, ext.attributes.POSITION);
    const values = new draco.DracoFloat32Array();
    decoder.GetAttributeFloatForAllPoints(mesh, att, values);
    const n = mesh.num_points();
    const origin = entry.originDropped ? entry.origin : [0, 0, 0];
    const decoded = [];
    for (let k = 0; k < n; k++) {
      const p = toZUp(json.nodes[0], [values.GetValue(3 * k), values.GetValue(3 * k + 1), values.GetValue(3 * k + 2)]);
      decoded.push([p[0] + origin[0], p[1] + origin[1], p[2] + origin[2]]);
    }
    const raw = fs.readFileSync(path.join(folder, entry.expected));
    const f64 = new Float64Array(raw.buffer, raw.byteOffset, raw.byteLength / 8);
    const expected = [];
    for (let k = 0; k < f64.length; k += 3) expected.push([f64[k], f64[k + 1], f64[k + 2]]);
    // Nearest neighbour through a hash grid of cell = tolerance.
    const worst = (from, to) => {
      const cell = entry.tolerance, grid = new Map();
      const key = (x, y, z) => `${x},${y},${z}`;
      to.forEach((p, k) => {
        const c = key(...p.map((v) => Math.floor(v / cell)));
        (grid.get(c) || grid.set(c, []).get(c)).push(k);
      });
      let w = 0;
      for (const p of from) {
        const c = p.map((v) => Math.floor(v / cell));
        let best = Infinity;
        for (let dx = -1; dx <= 1; dx++) for (let dy = -1; dy <= 1; dy++) for (let dz = -1; dz <= 1; dz++) {
          for (const k of grid.get(key(c[0] + dx, c[1] + dy, c[2] + dz)) || []) {
            const q = to[k];
            best = Math.min(best, Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]));
          }
        }
        w = Math.max(w, best);
      }
      return w;
    };
    const a = worst(decoded, expected), b = worst(expected, decoded);
    console.log(`${entry.glb}: draco3dgltf decoded ${n} points, ${mesh.num_faces()} triangles; ` +
      `max distance decoded->expected ${a.toExponential(3)}, expected->decoded ${b.toExponential(3)} (tolerance ${entry.tolerance})`);
    if (n !== entry.points || mesh.num_faces() !== entry.triangles) fail(`${entry.glb}: counts differ from the writer's`);
    if (!(a <= entry.tolerance && b <= entry.tolerance)) fail(`${entry.glb}: positions beyond the tolerance`);
    draco.destroy(values); draco.destroy(mesh); draco.destroy(decoder);
  }
}

// Tilesets.
const tilesets = fs.readdirSync(folder).filter((f) => f === 'tileset.json' || f.endsWith('.tileset.json'));
let official = null;
try { official = require('3d-tiles-validator'); } catch (e) { official = null; }
const isNum = (x) => typeof x === 'number' && Number.isFinite(x);
for (const name of tilesets) {
  const file = path.join(folder, name);
  if (official && official.Validators) {
    const result = await official.Validators.validateTilesetFile(file);
    console.log(`${name}: 3d-tiles-validator: ${result.numErrors} errors, ${result.numWarnings} warnings`);
    if (result.numErrors > 0) { console.log(result.serialize()); fail(`${name}: 3d-tiles-validator errors`); }
  } else {
    console.log(`${name}: 3d-tiles-validator is not installed (not on this registry): own schema check`);
  }
  const t = JSON.parse(fs.readFileSync(file, 'utf8'));
  const errors = [];
  if (!t.asset || !['1.0', '1.1'].includes(t.asset.version)) errors.push('asset.version must be 1.0 or 1.1');
  if (!isNum(t.geometricError) || t.geometricError < 0) errors.push('tileset geometricError');
  if (!t.root) errors.push('no root');
  let tiles = 0;
  const walk = (tile, parentError, where, isRoot) => {
    tiles++;
    if (!isNum(tile.geometricError) || tile.geometricError < 0) errors.push(`${where}: geometricError`);
    if (tile.geometricError > parentError) errors.push(`${where}: geometricError ${tile.geometricError} > parent's ${parentError}`);
    if (isRoot && !['ADD', 'REPLACE'].includes(tile.refine)) errors.push(`${where}: the root needs refine ADD or REPLACE`);
    if (tile.refine !== undefined && !['ADD', 'REPLACE'].includes(tile.refine)) errors.push(`${where}: refine`);
    if (tile.transform !== undefined && !(Array.isArray(tile.transform) && tile.transform.length === 16 && tile.transform.every(isNum)))
      errors.push(`${where}: transform must be 16 numbers`);
    const bv = tile.boundingVolume || {};
    const box = bv.box;
    if (!(Array.isArray(box) && box.length === 12 && box.every(isNum)) && !bv.region && !bv.sphere) errors.push(`${where}: boundingVolume`);
    if (tile.content) {
      const uri = tile.content.uri;
      const cfile = path.join(folder, uri || '');
      if (!uri || !fs.existsSync(cfile)) errors.push(`${where}: content ${uri} does not exist`);
      else if (uri.endsWith('.glb') && box) {
        // The content's bounds, in the tile's z-up frame, inside the box (axis-aligned boxes).
        const { json } = parseGlb(new Uint8Array(fs.readFileSync(cfile)));
        const acc = json.accessors[json.meshes[0].primitives[0].attributes.POSITION];
        const node = json.nodes[0];
        const corners = [];
        for (const x of [acc.min[0], acc.max[0]]) for (const y of [acc.min[1], acc.max[1]]) for (const z of [acc.min[2], acc.max[2]])
          corners.push(toZUp(node, [x, y, z]));
        for (const c of corners) for (let k = 0; k < 3; k++) {
          const half = Math.abs(box[3 + 4 * k]) + 1e-3;
          if (Math.abs(c[k] - box[k]) > half * (1 + 1e-6)) { errors.push(`${where}: ${uri} reaches outside its box on axis ${k}`); return; }
        }
      }
    }
    // Children inside their parent's box (axis-aligned boxes; a parent without a transform of
    // its own shares its children's frame): what REPLACE refinement's culling relies on.
    for (const [k, c] of (tile.children || []).entries()) {
      const cb = (c.boundingVolume || {}).box;
      if (!box || !cb || c.transform !== undefined) continue;
      for (let a = 0; a < 3; a++) {
        const ph = Math.abs(box[3 + 4 * a]) + 1e-6, ch = Math.abs(cb[3 + 4 * a]);
        if (cb[a] - ch < box[a] - ph || cb[a] + ch > box[a] + ph) { errors.push(`${where}.children[${k}]: box outside its parent's on axis ${a}`); break; }
      }
    }
    (tile.children || []).forEach((c, k) => walk(c, tile.geometricError, `${where}.children[${k}]`, false));
  };
  if (t.root) walk(t.root, t.geometricError, 'root', true);
  console.log(`${name}: own schema check: ${tiles} tiles, ${errors.length} errors`);
  errors.forEach((e) => fail(`${name}: ${e}`));
}
console.log(failures ? `${failures} failures` : 'all checks passed');
process.exit(failures ? 1 : 0);
