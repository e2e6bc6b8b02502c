// The browser check: serves <folder>'s glb files, three.js from <node_modules> and this viewer
// from 127.0.0.1 (a port the system picks), opens the viewer in headless Chromium, waits for
// its report, saves the screenshot and checks: every glb loaded, no console error, the image is
// not blank (1% of the pixels differ from the background, at least 8 colours).
// With `tileset` last, the page walks <folder>/tileset.json instead (every content loaded, the
// leaves drawn in place) and reports the time to the root's first frame.
//   node browser_check.mjs <node_modules> <folder> <chromium> <screenshot.png> [tileset]
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

const [modules, folder, chromium, screenshot, mode] = process.argv.slice(2);
const page = mode === 'tileset' ? 'viewer.html?mode=tileset' : 'viewer.html';
const here = path.dirname(fileURLToPath(import.meta.url));
const glbs = fs.readdirSync(folder).filter((f) => f.endsWith('.glb')).sort();
const types = { '.html': 'text/html', '.mjs': 'text/javascript', '.js': 'text/javascript', '.wasm': 'application/wasm',
  '.glb': 'model/gltf-binary', '.json': 'application/json' };

function send(res, file) {
  fs.readFile(file, (err, data) => {
    if (err) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
    res.end(data);
  });
}
// Only paths inside `root` are served.
const inside = (root, rel) => {
  const p = path.resolve(root, '.' + decodeURIComponent(rel));
  return p.startsWith(path.resolve(root) + path.sep) ? p : null;
};

let finish;
const done = new Promise((resolve) => { finish = resolve; });
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://127.0.0.1');
  if (url.pathname === '/__list') { res.writeHead(200, { 'Content-Type': 'application/json' }); res.end(JSON.stringify(glbs)); return; }
  if (url.pathname === '/__report' && req.method === 'POST') {
    const chunks = [];
    req.on('data', (c) => chunks.push(c));
    req.on('end', () => { res.writeHead(204); res.end(); finish(JSON.parse(Buffer.concat(chunks).toString())); });
    return;
  }
  if (url.pathname === '/favicon.ico') { res.writeHead(204); res.end(); return; }
  let file = null;
  if (url.pathname.startsWith('/three/')) file = inside(path.join(modules, 'three'), url.pathname.slice('/three'.length));
  else if (url.pathname.startsWith('/files/')) file = inside(folder, url.pathname.slice('/files'.length));
  else file = inside(here, url.pathname);
  if (!file) { res.writeHead(403); res.end(); return; }
  send(res, file);
});
await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
const port = server.address().port;
const profile = fs.mkdtempSync(path.join(path.dirname(path.resolve(screenshot)), 'chromium-profile-'));
const browser = spawn(chromium, ['--headless=new', '--no-sandbox', '--no-first-run', '--disable-extensions',
  '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist', '--window-size=800,600',
  '--enable-logging=stderr', '--v=0', `--user-data-dir=${profile}`, `http://127.0.0.1:${port}/${page}`],
  { stdio: ['ignore', 'ignore', 'pipe'] });
let browserLog = '';
browser.stderr.on('data', (d) => { browserLog += d.toString(); });
const timeout = new Promise((resolve) => setTimeout(() => resolve(null), 90000));
const result = await Promise.race([done, timeout]);
// Stop the browser we started and wait for it (its profile is removed after it is gone).
const exited = new Promise((resolve) => browser.once('exit', resolve));
browser.kill('SIGTERM');
if (!(await Promise.race([exited.then(() => true), new Promise((r) => setTimeout(() => r(false), 5000))]))) {
  browser.kill('SIGKILL');
  await exited;
}
server.close();
try { fs.rmSync(profile, { recursive: true, force: true, maxRetries: 5 }); } catch (e) { /* left in the build folder */ }

let failures = 0;
const fail = (m) => { console.log('FAIL ' + m); failures++; };
if (!result) {
  console.log(browserLog.split('\n').slice(-15).join('\n'));
  fail('no report from the page within 90 s');
  process.exit(1);
}
console.log(`served ${glbs.length} glb files on 127.0.0.1:${port}; WebGL: ${result.renderer || '?'}`);
for (const l of result.loaded) console.log(`  loaded ${l.name}: ${l.triangles} triangles, size ${l.size.map((v) => v.toFixed(3)).join(' x ')}`);
if (result.rootMs !== undefined) {
  // A benchmark figure (issue 18's goal: the root in under 2 s from localhost), printed, not
  // asserted: the time depends on the machine's load.
  console.log(`tileset: root shown ${result.rootMs.toFixed(0)} ms after the page started ` +
    `(tileset.json + root glb + Draco decoder + first frame); all ${result.loaded.length} tiles in ${result.allMs.toFixed(0)} ms`);
  const st = result.steps || {};
  console.log(`  (cumulative: WebGL renderer ${(st.renderer || 0).toFixed(0)} ms, tileset.json ${(st.json || 0).toFixed(0)} ms, ` +
    `root glb decoded ${(st.glb || 0).toFixed(0)} ms, first frame ${result.rootMs.toFixed(0)} ms)`);
}
for (const e of result.errors) fail('page: ' + e);
// Console errors Chromium logged that the page could not see (e.g. failed resource loads).
for (const line of browserLog.split('\n')) if (/CONSOLE.*(Uncaught|Error)/.test(line)) fail('chromium: ' + line.trim());
if (result.loaded.length !== glbs.length) fail(`${result.loaded.length} of ${glbs.length} glb files loaded`);
if (!result.png) { fail('no screenshot'); process.exit(1); }
const png = Buffer.from(result.png.split(',')[1], 'base64');
fs.writeFileSync(screenshot, png);

// PNG decode (8-bit RGB/RGBA, no interlace: what canvas.toDataURL writes).
function decodePng(b) {
  let at = 8, width = 0, height = 0, channels = 0;
  const idat = [];
  while (at < b.length) {
    const len = b.readUInt32BE(at), type = b.toString('ascii', at + 4, at + 8), data = b.subarray(at + 8, at + 8 + len);
    if (type === 'IHDR') {
      width = data.readUInt32BE(0); height = data.readUInt32BE(4);
      if (data[8] !== 8 || data[12] !== 0) throw new Error('unsupported PNG');
      channels = { 2: 3, 6: 4 }[data[9]];
      if (!channels) throw new Error('unsupported PNG colour type');
    } else if (type === 'IDAT') idat.push(data);
    at += 12 + len;
  }
  const raw = zlib.inflateSync(Buffer.concat(idat));
  const stride = width * channels, out = Buffer.alloc(height * stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)], row = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? out[y * stride + i - channels] : 0, up = y ? out[(y - 1) * stride + i] : 0;
      const c = y && i >= channels ? out[(y - 1) * stride + i - channels] : 0;
      let v = row[i];
      if (f === 1) v += a; else if (f === 2) v += up; else if (f === 3) v += (a + up) >> 1;
      else if (f === 4) { const p = a + up - c, pa = Math.abs(p - a), pb = Math.abs(p - up), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? up : c; }
      out[y * stride + i] = v & 255;
    }
  }
  return { width, height, channels, pixels: out };
}
const img = decodePng(png);
// The background is the top-left pixel's colour; a drawn pixel differs from it.
const bg = img.pixels.subarray(0, 3);
let drawn = 0;
const colours = new Set();
for (let i = 0; i < img.width * img.height; i++) {
  const p = img.pixels.subarray(i * img.channels, i * img.channels + 3);
  if (Math.abs(p[0] - bg[0]) + Math.abs(p[1] - bg[1]) + Math.abs(p[2] - bg[2]) > 12) drawn++;
  colours.add((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
}
const share = drawn / (img.width * img.height);
console.log(`screenshot ${screenshot}: ${img.width}x${img.height}, ${(100 * share).toFixed(1)}% of the pixels drawn, ${colours.size} colours`);
if (share < 0.01) fail('the screenshot is blank (less than 1% of the pixels differ from the background)');
if (colours.size < 8) fail('the screenshot has fewer than 8 colours: nothing shaded was drawn');
console.log(failures ? `${failures} failures` : 'browser check passed');
process.exit(failures ? 1 : 0);
