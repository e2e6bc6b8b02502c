// laz-perf (npm, WASM) decode throughput: the peer of `um_las_bench read file.laz`.
//   node lazperf_decode.mjs <node_modules dir> <file.laz> [repeats]
// Decodes every point `repeats` times (default 5; the first is a warm-up) into one point buffer
// (laz-perf's own loop: LASZip.getPoint), and prints the median and best M points/s of the warm
// runs, wall and CPU (process.cpuUsage), in the line format of um_las_bench.
import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const [modules, file, rep] = process.argv.slice(2);
const repeats = Math.max(2, Number(rep ?? 5));
const require = createRequire(path.join(path.resolve(modules), 'noop.js'));
const { createLazPerf } = require('laz-perf');
const L = await createLazPerf();
const wall = [], cpu = [];
let count = 0, format = 0;
for (let r = 0; r < repeats; r++) {
  const t0 = process.hrtime.bigint(), c0 = process.cpuUsage();
  const bytes = readFileSync(file); // the file read is timed, as in um_las_bench
  const p = L._malloc(bytes.length);
  L.HEAPU8.set(bytes, p);
  const z = new L.LASZip();
  z.open(p, bytes.length);
  count = z.getCount();
  format = z.getPointFormat();
  const d = L._malloc(z.getPointLength());
  for (let i = 0; i < count; i++) z.getPoint(d);
  L._free(d);
  z.delete();
  L._free(p);
  const s = Number(process.hrtime.bigint() - t0) / 1e9;
  const c = process.cpuUsage(c0);
  if (r > 0) {
    wall.push(count / s / 1e6);
    cpu.push(count / ((c.user + c.system) / 1e6) / 1e6);
  }
}
const median = (a) => { const b = [...a].sort((x, y) => x - y); return b[Math.floor((b.length - 1) / 2)]; };
console.log(`${file}: ${count} points (format ${format}), laz-perf ${require('laz-perf/package.json').version} under node ${process.version}; warm decode, ${wall.length} runs: wall median ${median(wall).toFixed(1)} (best ${Math.max(...wall).toFixed(1)}), CPU median ${median(cpu).toFixed(1)} M points/s`);
