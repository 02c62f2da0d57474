// examples/web/weights_stream.mjs: the page's reading of mimik-conference's
// JSON messages (channels, AU aliases, ranges, errors) and its follower
// (exponential smoothing, hold, linear decay, the snap to exact zero), against
// values computed by hand.
//
//   node --test tests/web/weights_stream.test.mjs
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { channelsOf, parseWeightsMessage, WeightsFollower } from '../../examples/web/weights_stream.mjs';

const fields = [
  { name: 'happiness', kind: 'emotion', slot: 0 },
  { name: 'surprise', kind: 'emotion', slot: 1 },
  { name: 'zygomaticus_major_left', kind: 'muscle', slot: 2 },
  { name: 'AU01', kind: 'action_unit', slot: 3 },
  { name: 'AU12', kind: 'action_unit', slot: 4 },
  { name: 'zygomaticus_major_left', kind: 'muscle_force', slot: 5 },
  { name: 'eyeBlinkLeft', kind: 'blendshape', slot: 6 },
];
const channels = channelsOf(fields);
const parse = (m) => parseWeightsMessage(m, channels, fields.length);

test('a message sets the channels it names and zeroes the rest', () => {
  const p = parse('{"t": 0.5, "weights": {"happiness": 0.7, "eyeBlinkLeft": 1, "AU12": 0.4}, "extra": [1, {"x": 2}]}');
  assert.equal(p.t, 0.5);
  assert.deepEqual(Array.from(p.weights), [Math.fround(0.7), 0, 0, 0, Math.fround(0.4), 0, 1]);
  assert.deepEqual(p.unknown, []);
  // An object works as well as its text (postMessage).
  assert.deepEqual(parse({ t: 0, weights: { surprise: 0.25 } }).weights[1], 0.25);
});

test('action units match by FACS number; _r is 0..5; _c and _neutral are skipped', () => {
  assert.equal(parse('{"t": 0, "weights": {"AU1": 1}}').weights[3], 1);
  assert.equal(parse('{"t": 0, "weights": {"AU001": 1}}').weights[3], 1);
  assert.equal(parse('{"t": 0, "weights": {"AU12_r": 2}}').weights[4], Math.fround(0.4));
  const skipped = parse('{"t": 0, "weights": {"AU12_c": 1, "_neutral": 0.9}}');
  assert.deepEqual(Array.from(skipped.weights), [0, 0, 0, 0, 0, 0, 0]);
  assert.deepEqual(skipped.unknown, []);
  assert.throws(() => parse('{"t": 0, "weights": {"AU1": 0.5, "AU01_r": 1}}'), /channel AU01 is named twice/);
  assert.throws(() => parse('{"t": 0, "weights": {"AU12_r": 5.1}}'), /outside \[0, 5\]/);
  // Muscles and forces are not channels of a stream.
  assert.deepEqual(parse('{"t": 0, "weights": {"zygomaticus_major_left": 1, "AU99": 1}}').unknown,
    ['zygomaticus_major_left', 'AU99']);
});

test('ranges: 1e-3 of rounding is clamped, more is an error', () => {
  const p = parse('{"t": 0, "weights": {"happiness": 1.0009, "surprise": -0.0009}}');
  assert.equal(p.weights[0], 1);
  assert.equal(p.weights[1], 0);
  assert.throws(() => parse('{"t": 0, "weights": {"happiness": 1.002}}'), /outside \[0, 1\]/);
  assert.throws(() => parse('{"t": 0, "weights": {"happiness": -0.5}}'), /outside/);
});

test('malformed messages say what is wrong', () => {
  for (const [m, why] of [
    ['not json', /not JSON/], ['[1, 2]', /a JSON object/], ['{"weights": {}}', /missing "t"/],
    ['{"t": -1, "weights": {}}', /"t" must be/], ['{"t": "0", "weights": {}}', /"t" must be/],
    ['{"t": 0}', /missing "weights"/], ['{"t": 0, "weights": [0.5]}', /"weights" must be an object/],
    ['{"t": 0, "weights": {"happiness": "0.5"}}', /must be a finite number/],
    ['{"t": 0, "weights": {"happiness": null}}', /must be a finite number/],
  ]) assert.throws(() => parse(m), why, m);
});

test('the follower smooths exponentially, holds, decays linearly and snaps to exact zero', () => {
  const f = new WeightsFollower(2, { smoothing: 0.1, hold: 0.5, decay: 1.0 });
  const out = new Float32Array(2);
  f.receive({ t: 0, weights: Float32Array.of(1, 0.5), unknown: [] }, 10);
  f.update(10.1, 0.1, out); // one time constant: 1 - 1/e of the way
  assert.ok(Math.abs(out[0] - (1 - Math.exp(-1))) < 1e-6);
  assert.ok(Math.abs(out[1] - 0.5 * (1 - Math.exp(-1))) < 1e-6);
  // Silent for 0.9 s: the target is 1 - (0.9 - 0.5) / 1.0 = 0.6 of the message.
  const jump = new WeightsFollower(1, { smoothing: 0, hold: 0.5, decay: 1.0 });
  jump.receive({ t: 0, weights: Float32Array.of(1), unknown: [] }, 0);
  jump.update(0.9, 0.9, out);
  assert.ok(Math.abs(out[0] - 0.6) < 1e-6);
  jump.update(1.6, 0.7, out);
  assert.equal(out[0], 0);
  // Smoothed down toward 0: below 1e-3 it is exactly 0.
  const slow = new WeightsFollower(1, { smoothing: 0.1, hold: 100, decay: 1 });
  slow.receive({ t: 0, weights: Float32Array.of(1), unknown: [] }, 0);
  slow.update(1, 10, out);
  slow.receive({ t: 1, weights: Float32Array.of(0), unknown: [] }, 1);
  let steps = 0;
  while (out[0] !== 0 && steps < 1000) {
    slow.update(1 + 0.01 * steps, 0.01, out);
    ++steps;
  }
  assert.equal(out[0], 0);
  assert.ok(steps > 10 && steps < 1000, `${steps} steps to rest`);
});

test('older messages are refused, unknown names warned once, sliders never decay', () => {
  const f = new WeightsFollower(1, { smoothing: 0, hold: 0.5, decay: 1.0 });
  assert.match(f.receive({ t: 2, weights: Float32Array.of(1), unknown: ['tongueOut'] }, 0), /"tongueOut"/);
  assert.equal(f.receive({ t: 3, weights: Float32Array.of(1), unknown: ['tongueOut'] }, 0), '');
  assert.throws(() => f.receive({ t: 1, weights: Float32Array.of(1), unknown: [] }, 0), /older/);
  const out = new Float32Array(1);
  f.set(0, 0.8);
  f.update(100, 1, out);
  assert.equal(out[0], Math.fround(0.8));
});

test('other members nest at most 16 levels, as in mimik-conference; a cyclic object is refused', () => {
  const deep = (d) => `{"t": 0, "weights": {}, "x": ${'['.repeat(d)}${']'.repeat(d)}}`;
  assert.equal(parse(deep(16)).t, 0);
  assert.throws(() => parse(deep(17)), /nesting deeper than 16 levels/);
  const cyclic = { t: 0, weights: {}, x: {} };
  cyclic.x.self = cyclic.x; // postMessage can send this (structured clone keeps cycles)
  assert.throws(() => parse(cyclic), /nesting deeper than 16 levels/);
});
