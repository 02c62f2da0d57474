// app.mjs - the page: loads a .mimik into the WebAssembly runtime, blends it
// every frame, draws it with WebGL2, and takes weights from sliders, presets,
// a WebSocket and window.postMessage (the JSON messages of mimik-conference).
//
// URL parameters (all optional):
//   face=URL          the .mimik to load (default: face.mimik, what serve.mjs serves)
//   ws=URL            WebSocket to read weight messages from (default: the
//                     serving host's /weights when served by serve.mjs; ws=off: none)
//   smoothing=0.08 hold=0.5 decay=1.0   as mimik-conference (seconds)
//   normals=blend|recompute   simd=auto|scalar|wasm-simd128   size=512
//   skip=0            leave out fields whose contribution is at most this (mm)
import { loadMimik } from './mimik/mimik.mjs';
import { FaceRenderer } from './face_renderer.mjs';
import { channelsOf, forEachMessageLine, parseWeightsMessage, WeightsFollower } from './weights_stream.mjs';

const params = new URLSearchParams(location.search);
const number = (name, fallback) => {
  const v = params.get(name);
  if (v === null) return fallback;
  const x = Number(v);
  if (!Number.isFinite(x) || x < 0) throw new Error(`URL parameter ${name}=${v}: expected a number >= 0`);
  return x;
};

// The paper's mix (Koch, Gross, Bosshard 1998): 70 % happiness + 30 % surprise.
const PAPER_PRESET = { happiness: 0.7, surprise: 0.3 };
// Kinds with sliders: what a client blends (the channels of a weights
// stream). Muscles and forces are the editor's.
const SLIDER_KINDS = { emotion: 'Emotions', blendshape: 'Tracker blendshapes', action_unit: 'Action units' };

const $ = (id) => document.getElementById(id);
const statusLine = (text, error = false) => {
  $('status').textContent = text;
  $('status').className = error ? 'error' : '';
};

const state = {
  runtime: null,
  face: null,
  renderer: null,
  follower: null,
  sliders: new Map(), // slot -> { slot, input, output, shown }
  channels: null,     // stream name -> field (channelsOf)
  blendOptions: { normals: params.get('normals') || 'blend', simd: params.get('simd') || 'auto',
                  skipBelow: number('skip', 0) },
  blendTimes: [],
  drawTimes: [],
  frameTimes: [],
  frames: 0,
  lastFrame: 0,
  waiters: [],
  messages: 0,
  rejected: 0,
  lastError: '',
};

function mean(list) {
  return list.length ? list.reduce((a, b) => a + b, 0) / list.length : 0;
}

function push(list, value) {
  list.push(value);
  if (list.length > 120) list.shift();
}

function buildSliders() {
  const groups = $('groups');
  groups.textContent = '';
  state.sliders.clear();
  const face = state.face;
  for (const [kind, title] of Object.entries(SLIDER_KINDS)) {
    const fields = face.fields.filter((f) => f.kind === kind);
    if (!fields.length) continue;
    const set = document.createElement('fieldset');
    const legend = document.createElement('legend');
    legend.textContent = `${title} (${fields.length})`;
    const box = document.createElement('div');
    box.className = 'sliders';
    set.append(legend, box);
    for (const f of fields) {
      const row = document.createElement('label');
      row.className = 'slider';
      const name = document.createElement('span');
      name.textContent = f.name;
      const input = document.createElement('input');
      Object.assign(input, { type: 'range', min: 0, max: 1, step: 0.01, value: 0 });
      input.dataset.field = f.name;
      const output = document.createElement('output');
      output.textContent = '0.00';
      // shown: the weight the slider last showed (NaN: show it again, e.g. after a drag).
      const entry = { slot: f.slot, input, output, shown: 0 };
      input.addEventListener('input', () => state.follower.set(f.slot, Number(input.value)));
      input.addEventListener('blur', () => { entry.shown = NaN; });
      row.append(name, input, output);
      box.append(row);
      state.sliders.set(f.slot, entry);
    }
    groups.append(set);
  }
}

/** Sets the target weights by name (others 0), as a preset or slider move does. */
function setWeights(weights) {
  const follower = state.follower;
  for (let i = 0; i < follower.target.length; ++i) follower.set(i, 0);
  for (const [name, value] of Object.entries(weights)) {
    const c = state.channels(name);
    const f = c && c !== 'skip' ? c : state.face.field(name);
    if (!f) throw new Error(`the face has no field "${name}"`);
    follower.set(f.slot, value);
  }
}

/** One weight message from a stream (text or object); returns '' or the reason it was skipped. */
function applyMessage(message, origin) {
  try {
    const parsed = parseWeightsMessage(message, state.channels, state.face.fields.length);
    const warning = state.follower.receive(parsed, performance.now() / 1000);
    ++state.messages;
    if (warning) console.warn(`mimik: ${origin}: ${warning}`);
    return '';
  } catch (e) {
    ++state.rejected;
    state.lastError = `${origin}: message ${state.messages + state.rejected}: ${e.message}; message skipped`;
    console.warn(`mimik: ${state.lastError}`);
    return e.message;
  }
}

function openFace(bytes, label) {
  const face = state.runtime.open(bytes); // throws MimikError on a bad file
  if (state.face) state.face.close();
  state.face = face;
  state.channels = channelsOf(face.fields);
  state.follower = new WeightsFollower(face.fields.length, {
    smoothing: number('smoothing', 0.08), hold: number('hold', 0.5), decay: number('decay', 1.0),
  });
  face.clearWeights();
  face.blend(state.blendOptions);
  state.renderer.setFace(face);
  buildSliders();
  const meta = face.metadata;
  const kinds = Object.entries(SLIDER_KINDS)
    .map(([k, t]) => `${face.fields.filter((f) => f.kind === k).length} ${t.toLowerCase()}`).join(', ');
  statusLine(`${label}: ${face.nodeCount} nodes, ${face.triangleCount} triangles, ${kinds}` +
             `${face.texture ? `, texture ${face.textureWidth}x${face.textureHeight}` : ''}` +
             `${meta?.baker ? `, baked by ${meta.baker}` : ''}; blend path ${state.runtime.simdBest}`);
}

function frame(now) {
  const face = state.face;
  if (face) {
    const dt = state.lastFrame ? (now - state.lastFrame) / 1000 : 0;
    if (state.lastFrame) push(state.frameTimes, now - state.lastFrame);
    state.lastFrame = now;
    state.follower.update(now / 1000, dt, face.weights); // straight into the module's memory
    try {
      const t0 = performance.now();
      face.blend(state.blendOptions);
      push(state.blendTimes, performance.now() - t0);
      if (state.lastError.startsWith('blend')) state.lastError = '';
    } catch (e) {
      state.lastError = `blend: ${e.message}`;
      $('stats').textContent = state.lastError;
    }
    push(state.drawTimes, state.renderer.draw());
    // The sliders follow the weights; the DOM is touched only where one moved.
    const weights = face.weights;
    for (const s of state.sliders.values()) {
      const w = weights[s.slot];
      if (w === s.shown) continue;
      s.shown = w;
      if (document.activeElement !== s.input) s.input.value = w;
      s.output.textContent = w.toFixed(2);
    }
    ++state.frames;
    if (state.frames % 15 === 0 && !state.lastError.startsWith('blend')) {
      $('stats').textContent =
        `blend ${mean(state.blendTimes).toFixed(3)} ms, draw ${mean(state.drawTimes).toFixed(2)} ms, ` +
        `frame interval ${mean(state.frameTimes).toFixed(1)} ms (means over ${state.blendTimes.length} frames)`;
    }
    if (state.lastError) $('stream').dataset.error = state.lastError;
  }
  if (state.waiters.length) {
    const waiters = state.waiters;
    state.waiters = [];
    for (const resolve of waiters) resolve();
  }
  requestAnimationFrame(frame);
}

function connectWebSocket() {
  let url = params.get('ws');
  if (url === 'off') return;
  if (!url) {
    if (location.protocol !== 'http:' && location.protocol !== 'https:') return;
    url = `${location.protocol === 'https:' ? 'wss' : 'ws'}://${location.host}/weights`;
  }
  const show = (text) => { $('stream').textContent = text; };
  const socket = new WebSocket(url);
  socket.addEventListener('open', () => show(`connected to ${url}`));
  socket.addEventListener('message', (event) => {
    if (typeof event.data !== 'string' || !state.face) return;
    forEachMessageLine(event.data, (text) => applyMessage(text, url));
    show(`${url}: ${state.messages} messages, ${state.rejected} skipped` +
         `${state.lastError ? `\nlast: ${state.lastError}` : ''}`);
  });
  socket.addEventListener('close', () => {
    show(`${url}: closed; reconnecting in 2 s`);
    setTimeout(connectWebSocket, 2000);
  });
}

async function main() {
  const size = number('size', 512);
  $('canvas').width = $('canvas').height = size;
  $('canvas').style.width = $('canvas').style.height = `${size}px`; // one canvas pixel per CSS pixel
  state.renderer = new FaceRenderer($('canvas'));
  state.runtime = await loadMimik({ simd: state.blendOptions.simd !== 'scalar' });
  const url = params.get('face') || 'face.mimik';
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  openFace(await response.arrayBuffer(), url);

  $('neutral').addEventListener('click', () => setWeights({}));
  $('paper').addEventListener('click', () => setWeights(PAPER_PRESET));
  $('file').addEventListener('change', async () => {
    const file = $('file').files[0];
    if (!file) return;
    try {
      openFace(await file.arrayBuffer(), file.name);
    } catch (e) {
      statusLine(`${file.name}: ${e.message}`, true);
    }
  });
  document.body.addEventListener('dragover', (e) => e.preventDefault());
  document.body.addEventListener('drop', async (e) => {
    e.preventDefault();
    const file = e.dataTransfer.files[0];
    if (!file) return;
    try {
      openFace(await file.arrayBuffer(), file.name);
    } catch (err) {
      statusLine(`${file.name}: ${err.message}`, true);
    }
  });
  // postMessage: the same JSON text, or the object itself, from an embedding page or a tracker tab.
  window.addEventListener('message', (event) => {
    if (state.face) applyMessage(event.data, `postMessage from ${event.origin || 'this page'}`);
  });
  connectWebSocket();
  requestAnimationFrame(frame);
}

// Hooks for tests and embedding pages.
window.mimikPage = {
  ready: main().catch((e) => {
    statusLine(e.message, true);
    throw e;
  }),
  get face() { return state.face; },
  setWeights,
  applyMessage,
  /** Resolves after the next drawn frame. */
  nextFrame: () => new Promise((resolve) => state.waiters.push(resolve)),
  /**
   * The cost of one frame, measured synchronously over `frames` frames: the
   * weights sweep the current target up and down, then blend, draw and wait
   * for the GPU (a 1-pixel readPixels). Returns mean and median ms of the
   * blend and of the whole frame.
   */
  measure(frames = 200) {
    const face = state.face;
    const base = Float32Array.from(state.follower.target);
    const gl = state.renderer.gl;
    const pixel = new Uint8Array(4);
    const blend = [];
    const total = [];
    for (let i = 0; i < frames; ++i) {
      const s = 0.5 + 0.5 * Math.sin(i / 10);
      for (let k = 0; k < base.length; ++k) face.weights[k] = base[k] * s;
      const t0 = performance.now();
      face.blend(state.blendOptions);
      const t1 = performance.now();
      state.renderer.draw();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      blend.push(t1 - t0);
      total.push(performance.now() - t0);
    }
    // The page's clock ticks in 0.1 ms steps (no cross-origin isolation): time the blend in a batch too.
    const batch = 500;
    const t0 = performance.now();
    for (let i = 0; i < batch; ++i) face.blend(state.blendOptions);
    const blendBatchMs = (performance.now() - t0) / batch;
    const median = (x) => [...x].sort((a, b) => a - b)[x.length >> 1];
    return { frames, blendBatchMs, blendMeanMs: mean(blend), frameMeanMs: mean(total),
             frameMedianMs: median(total) };
  },
  /** Frame statistics of the animation loop (ms). */
  stats: () => ({
    frames: state.frames, blendMs: mean(state.blendTimes), drawMs: mean(state.drawTimes),
    frameIntervalMs: mean(state.frameTimes), messages: state.messages, rejected: state.rejected,
    lastError: state.lastError, simd: state.runtime?.simdBest,
  }),
};
