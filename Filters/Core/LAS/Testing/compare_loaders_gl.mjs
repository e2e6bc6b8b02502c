// Reads the LAS files of um_las_interop_files with @loaders.gl/las (an independent reader) and
// compares its points, classes, intensities and colours with what our reader read (fN.ref).
//   node compare_loaders_gl.mjs <node_modules dir> <dir with f0..f3.las/.ref>
// Exit 0: all equal; 1: a difference or a read error; 77: @loaders.gl/las is not installed.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [modules, dir] = process.argv.slice(2);
let LASLoader;
try {
  const require = createRequire(path.join(path.resolve(modules), 'noop.js'));
  const entry = require.resolve('@loaders.gl/las');
  // the ESM build (the package's "import" entry) next to the resolved CommonJS one
  ({ LASLoader } = await import(pathToFileURL(entry.replace(/index\.cjs$/, 'index.js')).href));
} catch (e) {
  console.log(`SKIP: @loaders.gl/las is not installed under ${modules} (${e.message})`);
  process.exit(77);
}

let failures = 0;
for (const f of [0, 1, 2, 3]) {
  const las = readFileSync(path.join(dir, `f${f}.las`));
  const ref = readFileSync(path.join(dir, `f${f}.ref`));
  const buffer = las.buffer.slice(las.byteOffset, las.byteOffset + las.byteLength);
  const mesh = await LASLoader.parse(buffer, { las: { fp64: true, colorDepth: 16 }, worker: false });
  const pos = mesh.attributes.POSITION.value;
  const cls = mesh.attributes.classification.value;
  const inten = mesh.attributes.intensity.value;
  const col = mesh.attributes.COLOR_0 ? mesh.attributes.COLOR_0.value : null;
  const dv = new DataView(ref.buffer, ref.byteOffset, ref.byteLength);
  const n = Number(dv.getBigUint64(0, true));
  const bad = [];
  if (mesh.header.vertexCount !== n) bad.push(`${mesh.header.vertexCount} points, we read ${n}`);
  const hasRgb = f === 2 || f === 3;
  if (hasRgb !== !!col) bad.push(`colours ${col ? 'present' : 'missing'}`);
  for (let i = 0; i < n && bad.length < 5; i++) {
    const o = 8 + i * 33;
    for (let a = 0; a < 3; a++) {
      const ours = dv.getFloat64(o + 8 * a, true);
      if (pos[3 * i + a] !== ours) bad.push(`point ${i} axis ${a}: ${pos[3 * i + a]} vs ours ${ours}`);
    }
    if (cls[i] !== dv.getUint8(o + 24)) bad.push(`point ${i} class ${cls[i]} vs ours ${dv.getUint8(o + 24)}`);
    if (inten[i] !== dv.getUint16(o + 25, true)) bad.push(`point ${i} intensity ${inten[i]}`);
    if (hasRgb && col) {
      for (let k = 0; k < 3; k++) {
        // loaders.gl keeps 8 bits: the 16-bit value / 256, truncated
        const ours = Math.floor(dv.getUint16(o + 27 + 2 * k, true) / 256);
        if (col[4 * i + k] !== ours) bad.push(`point ${i} colour ${k}: ${col[4 * i + k]} vs ${ours}`);
      }
    }
  }
  if (bad.length) {
    failures++;
    console.log(`f${f}.las: MISMATCH\n  ${bad.join('\n  ')}`);
  } else {
    console.log(`f${f}.las: ${n} points, positions (fp64), classes, intensities${hasRgb ? ', colours' : ''} equal`);
  }
}
process.exit(failures ? 1 : 0);
