// The web page (examples/web) in a real browser: Debian's chromium, headless,
// driven by playwright-core (never a downloaded browser). Bakes the demo face
// with the small settings of the CLI tests, serves it with serve.mjs, and
// checks, on screenshots and on the canvas's pixels:
//   - one slider per emotion and per action unit / tracker field of the file;
//   - each emotion at weight 1 changes the picture (set through the three
//     inputs in turn: the WebSocket hub, window.postMessage, a slider);
//   - the paper's 70 % happiness + 30 % surprise preset differs from both;
//   - Neutral (the button, and a stream message naming no field) returns the
//     exact rest image, pixel for pixel and screenshot byte for byte;
//   - a malformed message is skipped and counted, a corrupt file is refused
//     with the loader's reason while the face stays;
// and records the page's frame time (blend, draw, frame interval) in
// OUT/frame_time.json and on stdout.
//
//   node tests/web/browser_test.mjs --bake build/mimik-bake --wasm build/wasm/web --out DIR
// Exit status 0 pass, 1 fail, 77 skipped (no chromium or playwright-core;
// a failure instead when MIMIK_WEB_REQUIRED=1).
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const CHROMIUM = '/usr/bin/chromium';
const FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
// The demo settings of tests/cli (cli.demo).
const DEMO_ARGS = ['--nodes', '1500', '--voxel-mm', '2', '--slice-mm', '2.5', '--size', '128x128'];

const args = { bake: null, wasm: null, out: null };
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, '')] = process.argv[i + 1];
for (const k of ['bake', 'wasm', 'out']) if (!args[k]) throw new Error(`--${k} is required`);

// MIMIK_WEB_REQUIRED=1 (scripts/test.sh --ci and --web): what is missing is
// a failure, not a skip, so CI cannot pass without the browser test.
function skip(why) {
  if (process.env.MIMIK_WEB_REQUIRED === '1') {
    console.error(`web.browser: FAILED: ${why}; MIMIK_WEB_REQUIRED=1 (scripts/test.sh --ci/--web) needs the browser test`);
    process.exit(1);
  }
  console.log(`web.browser: skipped: ${why}`);
  process.exit(77);
}
if (!existsSync(CHROMIUM)) skip(`${CHROMIUM} is missing (scripts/install_deps.sh installs Debian's chromium)`);
const requireTools = createRequire(path.join(root, 'tools/package.json'));
let chromium;
let WebSocket;
try {
  ({ chromium } = requireTools('playwright-core'));
  WebSocket = requireTools('ws');
} catch {
  skip('playwright-core or ws missing in tools/node_modules (scripts/install_deps.sh)');
}

mkdirSync(args.out, { recursive: true });
const scratch = mkdtempSync(path.join(os.tmpdir(), 'mimik-web-'));
const cleanup = [];
process.on('exit', () => {
  for (const f of cleanup.reverse()) {
    try { f(); } catch { /* best effort */ }
  }
  rmSync(scratch, { recursive: true, force: true });
});

// 1. Bake the demo face.
let t0 = Date.now();
const bake = spawnSync(args.bake, ['demo', '--out', path.join(scratch, 'demo'), ...DEMO_ARGS], { encoding: 'utf8' });
assert.equal(bake.status, 0, `mimik-bake demo failed:\n${bake.stdout}\n${bake.stderr}`);
const facePath = path.join(scratch, 'demo', 'demo.mimik');
const faceBytes = readFileSync(facePath);
console.log(`baked the demo face in ${((Date.now() - t0) / 1000).toFixed(1)} s (${faceBytes.length} bytes)`);

// 2. Serve it.
const server = spawn(process.execPath, [path.join(root, 'examples/web/serve.mjs'), facePath, '--port', '0',
  '--wasm', args.wasm], { stdio: ['ignore', 'pipe', 'inherit'] });
cleanup.push(() => server.kill('SIGTERM'));
const baseUrl = await new Promise((resolve, reject) => {
  let text = '';
  server.stdout.on('data', (d) => {
    text += d;
    const m = /serving (http:\/\/[^/ ]+\/)/.exec(text);
    if (m) resolve(m[1]);
  });
  server.on('exit', (code) => reject(new Error(`serve.mjs exited with ${code}: ${text}`)));
  setTimeout(() => reject(new Error('serve.mjs did not start in 10 s')), 10000);
});

// 3. The browser, with a fresh profile.
const profile = path.join(scratch, 'profile');
const context = await chromium.launchPersistentContext(profile, {
  executablePath: CHROMIUM, headless: true, args: FLAGS, viewport: { width: 1000, height: 720 },
});
cleanup.push(() => context.close());
const page = await context.newPage();
const pageErrors = [];
page.on('pageerror', (e) => pageErrors.push(e.message));
page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(m.text()); });
t0 = Date.now();
// No smoothing, and no decay while the test looks (a silent stream would return to neutral).
await page.goto(`${baseUrl}?smoothing=0&hold=1000`);
await page.evaluate(() => window.mimikPage.ready);
console.log(`page ready in ${((Date.now() - t0) / 1000).toFixed(1)} s`);

const info = await page.evaluate(() => {
  const f = window.mimikPage.face;
  return { emotions: f.emotions, fields: f.fields.map((x) => ({ name: x.name, kind: x.kind })),
           simd: window.mimikPage.stats().simd };
});
assert.equal(info.simd, 'wasm-simd128');
assert.equal(info.emotions.length, 6, `the demo has six emotions: ${info.emotions}`);
const ofKind = (kind) => info.fields.filter((f) => f.kind === kind).map((f) => f.name);
const blendshapes = ofKind('blendshape');
const actionUnits = ofKind('action_unit');
const sliders = await page.$$eval('input[type=range]', (xs) => xs.map((x) => x.dataset.field));
assert.deepEqual(sliders, [...info.emotions, ...blendshapes, ...actionUnits],
  'one slider per emotion, tracker blendshape and action unit');
console.log(`sliders: ${info.emotions.length} emotions, ${blendshapes.length} blendshapes, ${actionUnits.length} action units`);

// Waits until the page's weights are `expected` (name -> value, others 0), then two more frames.
async function settle(expected) {
  await page.waitForFunction((want) => {
    const f = window.mimikPage.face;
    return f.fields.every((x) => {
      const w = f.weights[x.slot];
      const goal = want[x.name] ?? 0;
      return f.field(x.name) !== x || Math.abs(w - goal) < 1e-6;
    });
  }, expected, { timeout: 10000 });
  await page.evaluate(() => window.mimikPage.nextFrame());
  await page.evaluate(() => window.mimikPage.nextFrame());
}

// The canvas's pixels (gl.readPixels) and a screenshot of it (PNG bytes).
async function capture(name) {
  const pixels = Buffer.from(await page.evaluate(() => {
    const r = document.getElementById('canvas').getContext('webgl2');
    const out = new Uint8Array(r.drawingBufferWidth * r.drawingBufferHeight * 4);
    r.readPixels(0, 0, r.drawingBufferWidth, r.drawingBufferHeight, r.RGBA, r.UNSIGNED_BYTE, out);
    let s = '';
    for (let i = 0; i < out.length; i += 0x8000) s += String.fromCharCode(...out.subarray(i, i + 0x8000));
    return btoa(s);
  }), 'base64');
  const png = await page.locator('#canvas').screenshot({ path: path.join(args.out, `${name}.png`) });
  return { pixels, png };
}

// Pixels (of 4 bytes) that differ by more than 2 levels in any channel.
function changed(a, b) {
  let n = 0;
  for (let i = 0; i < a.length; i += 4) {
    if (Math.abs(a[i] - b[i]) > 2 || Math.abs(a[i + 1] - b[i + 1]) > 2 || Math.abs(a[i + 2] - b[i + 2]) > 2) ++n;
  }
  return n;
}

await settle({});
const rest = await capture('neutral');
// The face's own pixels: those that are not the background colour of the first pixel.
let facePixels = 0;
for (let i = 0; i < rest.pixels.length; i += 4) {
  if (rest.pixels[i] !== rest.pixels[0] || rest.pixels[i + 1] !== rest.pixels[1]) ++facePixels;
}
assert.ok(facePixels > 0.2 * (rest.pixels.length / 4), `the face covers ${facePixels} pixels`);

// A WebSocket client of the hub, as a tracker would be.
const tracker = new WebSocket(`${baseUrl.replace('http', 'ws')}weights`);
await new Promise((resolve, reject) => { tracker.on('open', resolve); tracker.on('error', reject); });
cleanup.push(() => tracker.close());
let t = 0;
const send = (weights) => tracker.send(JSON.stringify({ t: (t += 0.1), weights }));

const results = {};
const routes = ['websocket', 'websocket', 'postMessage', 'postMessage', 'slider', 'slider'];
for (let e = 0; e < info.emotions.length; ++e) {
  const name = info.emotions[e];
  const route = routes[e % routes.length];
  if (route === 'websocket') {
    send({ [name]: 1 });
  } else if (route === 'postMessage') {
    await page.evaluate((m) => window.postMessage(m, '*'), JSON.stringify({ t: (t += 0.1), weights: { [name]: 1 } }));
  } else {
    await page.evaluate(() => window.mimikPage.setWeights({}));
    await page.locator(`input[data-field="${name}"]`).fill('1');
  }
  await settle({ [name]: 1 });
  const shot = await capture(name);
  const n = changed(shot.pixels, rest.pixels);
  results[name] = { route, changedPixels: n, fractionOfFace: n / facePixels };
  console.log(`${name} (${route}): ${n} pixels changed, ${(100 * n / facePixels).toFixed(1)} % of the face`);
  assert.ok(n >= 0.005 * facePixels, `${name} at weight 1 changes only ${n} of ${facePixels} face pixels`);
  // Back to neutral before the next emotion.
  if (route === 'slider') await page.locator(`input[data-field="${name}"]`).fill('0');
  else send({});
  await settle({});
}

// A tracker frame mixing kinds (mimik_blend_terms): an emotion, ARKit
// blendshapes and an OpenFace action-unit intensity in one message.
if (blendshapes.length && actionUnits.length) {
  send({ happiness: 0.5 });
  await settle({ happiness: 0.5 });
  const emotionOnly = await capture('happiness_50');
  const au = actionUnits[0];
  const facs = /^AU0*(\d+)/.exec(au)[1];
  const frameWeights = { happiness: 0.5, [blendshapes[0]]: 1, [blendshapes[blendshapes.length - 1]]: 1 };
  send({ ...frameWeights, [`AU${facs.padStart(2, '0')}_r`]: 2.5 });
  await settle({ ...frameWeights, [au]: 0.5 });
  const mixed = await capture('tracker_frame');
  const n = changed(mixed.pixels, emotionOnly.pixels);
  console.log(`tracker frame (${Object.keys(frameWeights).join(', ')}, ${au} 0.5): ${n} pixels changed against happiness 0.5 alone`);
  assert.ok(n > 0, 'the tracker fields change nothing');
  send({});
  await settle({});
}

// The paper's preset.
await page.getByRole('button', { name: '70 % happiness + 30 % surprise' }).click();
await settle({ happiness: 0.7, surprise: 0.3 });
const paper = await capture('paper_70_happiness_30_surprise');
const paperChanged = changed(paper.pixels, rest.pixels);
console.log(`70 % happiness + 30 % surprise: ${paperChanged} pixels changed`);
assert.ok(paperChanged >= 0.005 * facePixels);

// The page draws what the baker's previews show: mimik_render (mimik-bake
// render, the same camera framing, lighting, texture and blended normals)
// against the page's canvas, at rest and for the paper's mix. The two
// rasterisers differ in antialiasing and texture filtering, and mimik_render
// culls the back faces the page darkens (the mouth's inside), so the check
// is statistical. Measured on the demo face (78 150 face pixels, outline
// 1 117): the silhouettes (pixels unlike each image's own background)
// overlap with IoU 0.9935; within the face the median pixel differs by 1
// level (in its largest channel), 1.4 % of them by more than 32 (the edges
// and the mouth's inside). Bounds, from what they must rule out (measured
// by doing it): IoU >= 0.98 (mimik_render's own silhouette against itself
// shifted 2 pixels: 0.978, zoomed 1 %: 0.980, 2 %: 0.961); median <= 4
// levels and <= 5 % of the face beyond 32 (the page's texture flipped in v:
// median 20, 38 %; its key light mirrored left-right: median 68, 75 %).
async function decodePng(file) {
  const b64 = readFileSync(file).toString('base64');
  return Buffer.from(await page.evaluate(async (data) => {
    const bytes = Uint8Array.from(atob(data), (ch) => ch.charCodeAt(0));
    const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }),
      { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
    const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    const context = canvas.getContext('2d');
    context.drawImage(bitmap, 0, 0);
    const rgba = context.getImageData(0, 0, bitmap.width, bitmap.height).data;
    let s = '';
    for (let i = 0; i < rgba.length; i += 0x8000) s += String.fromCharCode(...rgba.subarray(i, i + 0x8000));
    return btoa(s);
  }, b64), 'base64');
}
const nativeComparison = {};
async function compareWithNative(name, pagePixels, weights) {
  const out = path.join(args.out, `native_${name}.png`);
  const render = spawnSync(args.bake, ['render', facePath, '--normals', 'blend', '--size', '512x512',
    '--out', out, ...(weights ? ['--weights', weights] : [])], { encoding: 'utf8' });
  assert.equal(render.status, 0, `mimik-bake render failed:\n${render.stdout}\n${render.stderr}`);
  const native = await decodePng(out);
  const size = 512;
  assert.equal(native.length, size * size * 4);
  assert.equal(pagePixels.length, size * size * 4);
  const unlike = (px, i, bg) => Math.max(Math.abs(px[i] - bg[0]), Math.abs(px[i + 1] - bg[1]),
    Math.abs(px[i + 2] - bg[2])) > 6;
  const nativeBg = [native[0], native[1], native[2]];
  const pageBg = [pagePixels[0], pagePixels[1], pagePixels[2]];
  let inNative = 0;
  let inPage = 0;
  let inBoth = 0;
  const diffs = [];
  for (let y = 0; y < size; ++y) {
    for (let x = 0; x < size; ++x) {
      const i = 4 * (y * size + x);
      const j = 4 * ((size - 1 - y) * size + x); // readPixels' rows run bottom to top
      const a = unlike(native, i, nativeBg);
      const b = unlike(pagePixels, j, pageBg);
      inNative += a;
      inPage += b;
      if (a && b) {
        ++inBoth;
        diffs.push(Math.max(Math.abs(native[i] - pagePixels[j]), Math.abs(native[i + 1] - pagePixels[j + 1]),
          Math.abs(native[i + 2] - pagePixels[j + 2])));
      }
    }
  }
  diffs.sort((p, q) => p - q);
  const iou = inBoth / (inNative + inPage - inBoth);
  const median = diffs[diffs.length >> 1];
  const beyond = diffs.filter((d) => d > 32).length / diffs.length;
  nativeComparison[name] = { iou, medianLevels: median, fractionBeyond32: beyond };
  console.log(`${name} against mimik-bake render: silhouette IoU ${iou.toFixed(4)}, median difference ` +
              `${median} levels, ${(100 * beyond).toFixed(2)} % of the face beyond 32`);
  assert.ok(iou >= 0.98, `${name}: the page's silhouette differs from mimik_render's (IoU ${iou})`);
  assert.ok(median <= 4, `${name}: the page's colours differ from mimik_render's (median ${median} levels)`);
  assert.ok(beyond <= 0.05, `${name}: ${(100 * beyond).toFixed(1)} % of the face differs from mimik_render's by > 32`);
}
await compareWithNative('neutral', rest.pixels, null);
await compareWithNative('paper_70_happiness_30_surprise', paper.pixels, 'happiness=0.7,surprise=0.3');

// Neutral returns the exact rest image: the button ...
await page.getByRole('button', { name: 'Neutral' }).click();
await settle({});
const back = await capture('neutral_again');
assert.ok(back.pixels.equals(rest.pixels), `Neutral: ${changed(back.pixels, rest.pixels)} pixels differ from rest`);
assert.ok(back.png.equals(rest.png), 'Neutral: the screenshot differs from the rest screenshot');
// ... and a stream message that names no field.
send({ happiness: 0.5 });
await settle({ happiness: 0.5 });
send({});
await settle({});
assert.ok((await capture('neutral_stream')).pixels.equals(rest.pixels), 'stream neutral is not the rest image');

// A malformed message is skipped and counted; the face keeps going.
const before = await page.evaluate(() => window.mimikPage.stats());
tracker.send('{"t": 99, "weights": {"happiness": 7}}');
tracker.send('not json');
await page.waitForFunction((n) => window.mimikPage.stats().rejected >= n + 2, before.rejected, { timeout: 10000 });
const after = await page.evaluate(() => window.mimikPage.stats());
assert.match(after.lastError, /not JSON/);

// A corrupt file is refused with the loader's reason; the face stays.
const corrupt = Buffer.from(faceBytes);
corrupt[corrupt.length >> 1] ^= 0x40;
await page.setInputFiles('#file', { name: 'corrupt.mimik', mimeType: 'application/octet-stream', buffer: corrupt });
await page.waitForFunction(() => document.getElementById('status').className === 'error', null, { timeout: 10000 });
const status = await page.textContent('#status');
assert.match(status, /corrupt\.mimik: mimik: open: MIMIK_ERROR_CHECKSUM_MISMATCH/);
await settle({});
assert.ok((await capture('after_corrupt_file')).pixels.equals(rest.pixels), 'the face changed after a refused file');

// 4. Frame time: the animation loop over 120 frames of the paper's mix, and
// 200 frames measured synchronously (blend + draw + wait for the GPU).
await page.evaluate(() => window.mimikPage.setWeights({ happiness: 0.7, surprise: 0.3 }));
for (let i = 0; i < 120; ++i) await page.evaluate(() => window.mimikPage.nextFrame());
const stats = await page.evaluate(() => window.mimikPage.stats());
const measured = await page.evaluate(() => window.mimikPage.measure(200));
const nodes = await page.evaluate(() => window.mimikPage.face.nodeCount);
const triangles = await page.evaluate(() => window.mimikPage.face.triangleCount);
const renderer = await page.evaluate(() => {
  const gl = document.getElementById('canvas').getContext('webgl2');
  const ext = gl.getExtension('WEBGL_debug_renderer_info');
  return gl.getParameter(ext ? ext.UNMASKED_RENDERER_WEBGL : gl.RENDERER);
});
const frameTime = { userAgent: await page.evaluate(() => navigator.userAgent), renderer, nodes, triangles,
                    loop: stats, measured, results, facePixels, nativeComparison };
writeFileSync(path.join(args.out, 'frame_time.json'), `${JSON.stringify(frameTime, null, 2)}\n`);
console.log(`frame time (headless chromium, ${renderer}; ${nodes} nodes, ${triangles} triangles, 512x512, ` +
            `blended normals): blend ${(1000 * measured.blendBatchMs).toFixed(1)} us, whole frame (blend + upload + ` +
            `draw + GPU finish) ${measured.frameMedianMs.toFixed(2)} ms median over ${measured.frames} frames; ` +
            `animation loop: blend ${stats.blendMs.toFixed(3)} ms, frame interval ${stats.frameIntervalMs.toFixed(1)} ms`);
assert.ok(measured.frameMedianMs > 0 && measured.blendBatchMs < measured.frameMedianMs);
assert.deepEqual(pageErrors.filter((e) => !/GPU stall/.test(e)), [], 'errors in the page');
console.log(`web.browser: passed; screenshots in ${pathToFileURL(args.out)}`);
process.exit(0);
