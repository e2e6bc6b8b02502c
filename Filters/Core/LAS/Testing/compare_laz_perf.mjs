// Decodes every NAME.laz of a folder with laz-perf (an independent LAZ implementation, WASM) and
// compares each decoded record byte for byte with the records of NAME.las (the same cloud
// written uncompressed), the point count and format with the LAS header, and, when NAME.ours
// exists (our decoder's records of NAME.laz), with ours too.
//   node compare_laz_perf.mjs <node_modules dir> <dir>
// Exit 0: all equal; 1: a difference or a decode error; 77: laz-perf is not installed.
import { readFileSync, readdirSync, existsSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [modules, dir] = process.argv.slice(2);
let createLazPerf;
try {
  const require = createRequire(path.join(path.resolve(modules), 'noop.js'));
  ({ createLazPerf } = require('laz-perf'));
} catch (e) {
  console.log(`SKIP: laz-perf is not installed under ${modules} (${e.message})`);
  process.exit(77);
}
const L = await createLazPerf();

// Decodes a LAZ file with laz-perf: { count, format, length, records (Buffer) }.
export function decode(bytes) {
  const p = L._malloc(bytes.length);
  L.HEAPU8.set(bytes, p);
  const z = new L.LASZip();
  try {
    z.open(p, bytes.length);
    const count = z.getCount(), length = z.getPointLength(), format = z.getPointFormat();
    const out = Buffer.alloc(count * length);
    const d = L._malloc(length);
    for (let i = 0; i < count; i++) {
      z.getPoint(d);
      out.set(L.HEAPU8.subarray(d, d + length), i * length);
    }
    L._free(d);
    return { count, format, length, records: out };
  } finally {
    z.delete();
    L._free(p);
  }
}

let failures = 0, files = 0;
for (const name of readdirSync(dir).filter((f) => f.endsWith('.laz')).sort()) {
  const lasName = name.replace(/\.laz$/, '.las');
  if (!existsSync(path.join(dir, lasName))) continue;
  files++;
  const las = readFileSync(path.join(dir, lasName));
  const offset = las.readUInt32LE(96), recLen = las.readUInt16LE(105);
  const count = las[25] >= 4 ? Number(las.readBigUInt64LE(247)) : las.readUInt32LE(107);
  const format = las[104] & 0x3f;
  let got;
  try {
    got = decode(readFileSync(path.join(dir, name)));
  } catch (e) {
    failures++;
    console.log(`${name}: laz-perf could not decode it: ${e.message ?? e}`);
    continue;
  }
  const bad = [];
  if (got.count !== count) bad.push(`${got.count} points, the LAS has ${count}`);
  if (got.format !== format) bad.push(`format ${got.format}, the LAS has ${format}`);
  if (got.length !== recLen) bad.push(`records of ${got.length} bytes, the LAS has ${recLen}`);
  let differing = 0, first = -1;
  for (let i = 0; i < Math.min(got.count, count) && bad.length === 0; i++) {
    const a = got.records.subarray(i * recLen, (i + 1) * recLen);
    const b = las.subarray(offset + i * recLen, offset + (i + 1) * recLen);
    if (Buffer.compare(a, b) !== 0) {
      if (first < 0) first = i;
      differing++;
    }
  }
  if (differing) bad.push(`${differing} records differ, the first is record ${first}`);
  const oursName = name.replace(/\.laz$/, '.ours');
  let ours = '';
  if (existsSync(path.join(dir, oursName))) {
    const o = readFileSync(path.join(dir, oursName));
    if (Buffer.compare(o, got.records) !== 0) {
      let i = 0;
      while (i < got.count && Buffer.compare(o.subarray(i * recLen, (i + 1) * recLen), got.records.subarray(i * recLen, (i + 1) * recLen)) === 0) i++;
      bad.push(`our decoder's records differ from laz-perf's (${o.length} vs ${got.records.length} bytes, first difference in record ${i})`);
    } else {
      ours = ' and to our decoder\'s';
    }
  }
  if (bad.length) {
    failures++;
    console.log(`${name}: MISMATCH\n  ${bad.join('\n  ')}`);
  } else {
    console.log(`${name}: laz-perf decodes ${count} records of format ${format}, byte-identical to ${lasName}${ours}`);
  }
}
if (files === 0) {
  console.log(`no .laz/.las pairs in ${dir}`);
  process.exit(1);
}
process.exit(failures ? 1 : 0);
