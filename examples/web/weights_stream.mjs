// weights_stream.mjs - the weight messages mimik-conference reads
// (docs/conference.md), for a page: one JSON object per message,
//
//   {"t": 0.5, "weights": {"happiness": 0.7, "eyeBlinkLeft": 1, "AU12": 0.4}}
//
// "t" (seconds, finite, >= 0) and "weights" (an object of numbers) are
// required; other members are ignored. The channels are the face's emotion,
// tracker blendshape and action-unit fields; a message may mix them. Action
// units match by FACS number: "AU1", "AU01" and OpenFace's intensity column
// "AU01_r" (FACS 0..5, divided by 5) all set AU01; OpenFace's presence
// columns ("AU01_c") and MediaPipe's "_neutral" score are known and skipped.
// A channel named twice in one message is an error. A message is the full
// state: channels it does not name get weight 0. Weights must lie in [0, 1]
// ("AUxx_r" in [0, 5]); values within 1e-3 outside are clamped (rounding
// noise), anything else makes the message out of range. Unknown names are
// ignored with one warning per name. A message older than the previous one
// is skipped. A WebSocket text frame may carry several messages, one per line
// (NDJSON), as a file or stdin does for mimik-conference; postMessage may send
// the text or the object itself. Members may nest 16 levels, as
// mimik-conference allows. (Where the two still differ: JSON.parse keeps the
// last of two equal keys, where mimik-conference's own parser reports them;
// mimik-conference also refuses numbers written with more than 63 characters
// and lines over 64 KiB. tests/web/conference_parity.test.mjs feeds both the
// same messages.)
//
// Timing is live, as for mimik-conference's UDP input: a message takes
// effect on the frame it arrives for. WeightsFollower then smooths, holds
// and decays like the conference client (--smoothing 0.08, --hold 0.5,
// --decay 1.0 by default).

export const kClampTolerance = 1e-3;
// Members other than "t" and "weights" may nest values this deep (a member's
// value is level 1), as mimik-conference's parser allows (kMaxDepth).
export const kMaxDepth = 16;

function tooDeep(value, depth) {
  if (depth > kMaxDepth) return true;
  if (value === null || typeof value !== 'object') return false;
  for (const v of Array.isArray(value) ? value : Object.values(value)) {
    if (tooDeep(v, depth + 1)) return true;
  }
  return false;
}

/**
 * The messages of a text (a WebSocket frame, an NDJSON file), one per line,
 * as mimik-conference reads a file: each line trimmed, empty lines and lines
 * starting with '#' skipped. Calls fn(message, lineNumber) (from 1).
 */
export function forEachMessageLine(text, fn) {
  const lines = text.split('\n');
  for (let i = 0; i < lines.length; ++i) {
    const message = lines[i].trim();
    if (message && !message.startsWith('#')) fn(message, i + 1);
  }
}

const AU_NAME = /^AU0*([1-9][0-9]*)(_r|_c)?$/;

/**
 * The channels of a face: fields is face.fields ({name, kind, slot}). Returns
 * a function name -> { slot, channel, range } (range 1, or 5 for AUxx_r),
 * 'skip' for names that are known and ignored, or undefined.
 */
export function channelsOf(fields) {
  const exact = new Map();
  const byFacs = new Map();
  for (const f of fields) {
    if (!['emotion', 'blendshape', 'action_unit'].includes(f.kind)) continue;
    if (!exact.has(f.name)) exact.set(f.name, f);
    const au = f.kind === 'action_unit' ? AU_NAME.exec(f.name) : null;
    if (au && !au[2] && !byFacs.has(au[1])) byFacs.set(au[1], f);
  }
  return (name) => {
    const au = AU_NAME.exec(name);
    if (au) {
      if (au[2] === '_c') return 'skip';
      const f = byFacs.get(au[1]);
      return f ? { slot: f.slot, channel: f.name, range: au[2] === '_r' ? 5 : 1 } : undefined;
    }
    if (name === '_neutral') return 'skip';
    const f = exact.get(name);
    return f ? { slot: f.slot, channel: f.name, range: 1 } : undefined;
  };
}

/**
 * Parses one message (a JSON string or an already parsed object) with the
 * channels of channelsOf() over count weights. Returns { t, weights:
 * Float32Array(count), unknown: [names] } or throws an Error whose message
 * says what is wrong.
 */
export function parseWeightsMessage(message, channels, count) {
  let m = message;
  if (typeof m === 'string') {
    try {
      m = JSON.parse(m);
    } catch (e) {
      throw new Error(`not JSON (${e.message})`);
    }
  }
  if (m === null || typeof m !== 'object' || Array.isArray(m)) throw new Error('a message is a JSON object');
  // Also bounds the walk over an object sent by postMessage (which may be cyclic).
  if (tooDeep(m, 0)) throw new Error(`nesting deeper than ${kMaxDepth} levels`);
  if (!('t' in m)) throw new Error('missing "t"');
  if (typeof m.t !== 'number' || !Number.isFinite(m.t) || m.t < 0) {
    throw new Error(`"t" must be a finite number >= 0, not ${JSON.stringify(m.t)}`);
  }
  if (!('weights' in m)) throw new Error('missing "weights"');
  const w = m.weights;
  if (w === null || typeof w !== 'object' || Array.isArray(w)) throw new Error('"weights" must be an object');
  const weights = new Float32Array(count);
  const seen = new Map();
  const unknown = [];
  for (const [name, value] of Object.entries(w)) {
    if (typeof value !== 'number' || !Number.isFinite(value)) {
      throw new Error(`weight "${name}" must be a finite number, not ${JSON.stringify(value)}`);
    }
    const c = channels(name);
    if (c === 'skip') continue;
    if (c === undefined) {
      unknown.push(name);
      continue;
    }
    if (value < -kClampTolerance || value > c.range + kClampTolerance) {
      throw new Error(`weight "${name}" = ${value} is outside [0, ${c.range}]`);
    }
    if (seen.has(c.slot)) throw new Error(`channel ${c.channel} is named twice ("${seen.get(c.slot)}", "${name}")`);
    seen.set(c.slot, name);
    weights[c.slot] = Math.min(1, Math.max(0, value / c.range));
  }
  return { t: m.t, weights, unknown };
}

/**
 * Follows the latest message's weights: exponential smoothing with time
 * constant `smoothing` (s, 0 = jump); the target holds `hold` s after the
 * last message, then ramps linearly to 0 over `decay` s. Once the target is
 * 0, a weight below 1e-3 snaps to exactly 0, so a silent stream returns to
 * the exact rest pose.
 */
export class WeightsFollower {
  constructor(count, { smoothing = 0.08, hold = 0.5, decay = 1.0 } = {}) {
    this.smoothing = smoothing;
    this.hold = hold;
    this.decay = decay;
    this.target = new Float32Array(count);
    this.current = new Float32Array(count);
    this.lastMessageTime = -Infinity; // seconds, the clock of update()
    this.lastT = -Infinity;           // the stream's "t"
    this.warned = new Set();
    this.streaming = false;
  }

  /** A parsed message arrived at time now (s). Returns a warning string or ''. */
  receive(parsed, now) {
    if (parsed.t < this.lastT) throw new Error(`t = ${parsed.t} is older than the previous message (${this.lastT})`);
    this.lastT = parsed.t;
    this.target.set(parsed.weights);
    this.lastMessageTime = now;
    this.streaming = true;
    const fresh = parsed.unknown.filter((n) => !this.warned.has(n));
    fresh.forEach((n) => this.warned.add(n));
    return fresh.length ? `unknown field ${fresh.map((n) => `"${n}"`).join(', ')} ignored` : '';
  }

  /** Sets the target by hand (sliders, presets): no hold or decay applies. */
  set(index, value) {
    this.target[index] = value;
    this.streaming = false;
  }

  /** Advances to time now (s) by dt (s); writes the weights into out. */
  update(now, dt, out) {
    let scale = 1;
    if (this.streaming) {
      const silent = now - this.lastMessageTime;
      if (silent > this.hold) scale = this.decay > 0 ? Math.max(0, 1 - (silent - this.hold) / this.decay) : 0;
    }
    const alpha = this.smoothing > 0 ? 1 - Math.exp(-Math.max(0, dt) / this.smoothing) : 1;
    for (let i = 0; i < this.current.length; ++i) {
      const goal = this.target[i] * scale;
      let w = this.current[i] + alpha * (goal - this.current[i]);
      if (goal === 0 && Math.abs(w) < 1e-3) w = 0;
      this.current[i] = w;
      out[i] = w;
    }
  }
}
