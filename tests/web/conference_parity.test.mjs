// The page reads weight messages as mimik-conference does: the same NDJSON
// lines go through mimik-conference (--input FILE, the C parser of
// examples/conference) and through the page's reading (forEachMessageLine,
// parseWeightsMessage, WeightsFollower.receive of examples/web/weights_stream.mjs)
// with the channels of the committed sample; both must accept and skip the
// same lines and warn about the same unknown names.
//
//   MIMIK_CONFERENCE=build/examples/conference/mimik-conference MIMIK_WEB_DIR=build/wasm/web \
//     node --test tests/web/conference_parity.test.mjs
//
// Not compared, known to differ (weights_stream.mjs says so): two equal keys
// in one object (JSON.parse keeps the last, mimik-conference reports them),
// numbers written with more than 63 characters and lines over 64 KiB
// (mimik-conference refuses them).
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { test } from 'node:test';
import { fileURLToPath, pathToFileURL } from 'node:url';

import {
  channelsOf, forEachMessageLine, parseWeightsMessage, WeightsFollower,
} from '../../examples/web/weights_stream.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const samplePath = path.resolve(here, '../../formats/samples/v1/tiny.mimik');
const conference = process.env.MIMIK_CONFERENCE;
const webDir = process.env.MIMIK_WEB_DIR;
if (!conference || !webDir) throw new Error('MIMIK_CONFERENCE and MIMIK_WEB_DIR must be set');

const nested = (open, close, depth, inner = '') => open.repeat(depth) + inner + close.repeat(depth);
const objects = (depth) => '{"a": '.repeat(depth) + '1' + '}'.repeat(depth);

// The sample's channels: happiness, sadness, surprise (emotions), AU12; its
// muscle and force are no channels of a stream. Times rise unless a line
// tests the order.
const LINES = [
  '{"t": 0, "weights": {"happiness": 0.7, "AU12": 0.4}}',
  '{"t": 0.01, "weights": {"happiness": 1.0009, "sadness": -0.0009}}', // clamped
  '{"t": 0.02, "weights": {"happiness": 1.002}}',
  '{"t": 0.03, "weights": {"surprise": -0.5}}',
  'not json',
  '[1, 2]',
  '42',
  '"text"',
  'null',
  '{"weights": {}}',
  '{"t": -1, "weights": {}}',
  '{"t": "0", "weights": {}}',
  '{"t": true, "weights": {}}',
  '{"t": 1e999, "weights": {}}',
  '{"t": 0.04}',
  '{"t": 0.05, "weights": [0.5]}',
  '{"t": 0.05, "weights": null}',
  '{"t": 0.06, "weights": {"happiness": "0.5"}}',
  '{"t": 0.06, "weights": {"happiness": 1e999}}',
  '{"t": 0.07, "weights": {"AU12_r": 2.5}}',
  '{"t": 0.08, "weights": {"AU12_r": 5.1}}',
  '{"t": 0.085, "weights": {"AU012": 0.5}}',
  '{"t": 0.09, "weights": {"AU12": 0.5, "AU012_r": 1}}',
  '{"t": 0.1, "weights": {"AU12_c": 1, "_neutral": 0.9}}',
  '{"t": 0.11, "weights": {"bogus": 1, "zygomaticus_major_left": 1, "AU99": 1, "happiness": 0.2}}',
  '{"t": 0.05, "weights": {}}', // older than the previous message
  '{"t": 0.11, "weights": {"AU1": 0.5}}', // the same time again; no AU01 in the sample
  '{"t": 0.12, "weights": {"sadness": 0.3}, "extra": [1, {"x": [2, {"y": null}]}], "s": "a\\"b"}',
  '',
  '# a comment',
  '   {"t": 0.13, "weights": {}}   ',
  '  # an indented comment',
  '{"t": 0.15, "weights": {}} x',
  '{"t": 0.16, "weights": {}},',
  "{'t': 0.165, 'weights': {}}",
  '{"t": 0.17, "weights": {"happiness": 0.5,}}',
  '{"t": 0.18, "weights": {"happiness": .5}}',
  '{"t": 0.18, "weights": {"happiness": 01}}',
  '{"t": 0.18, "weights": {"happiness": 1.}}',
  '{"t": 0.18, "weights": {"happiness": 0.5}, "n": NaN}',
  '{"t": 0.19, "weights": {"happiness": 5e-1, "surprise": -0}}',
  '{"t": 0.21, "weights": {"happ\\u0069ness": 0.5}}',
  // Nesting of other members: 16 levels pass, 17 do not.
  ...[15, 16, 17].map((d, i) => `{"t": ${0.22 + i / 100}, "weights": {}, "x": ${nested('[', ']', d)}}`),
  ...[14, 15, 16].map((d, i) => `{"t": ${0.25 + i / 100}, "weights": {}, "x": ${objects(d)}}`),
  '{"t": 0.3, "weights": {"surprise": 1}}\t',
];

// Reads mimik-conference's report: the lines it skipped and the names it warned about.
function conferenceReading(file) {
  const r = spawnSync(conference, [samplePath, '--input', file, '--duration', '2', '--fps', '2',
    '--size', '16x16'], { encoding: 'utf8' });
  assert.equal(r.status, 0, `mimik-conference failed:\n${r.stderr}`);
  const skipped = [];
  const warned = new Map();
  const prefix = `mimik-conference: ${file}:`;
  for (const line of r.stderr.split('\n')) {
    const m = line.startsWith(prefix) ? /^(\d+): (.*)$/.exec(line.slice(prefix.length)) : null;
    if (!m) continue;
    if (m[2].endsWith('; message skipped')) skipped.push(Number(m[1]));
    else if (m[2].startsWith('warning: unknown name')) warned.set(Number(m[1]), [...m[2].matchAll(/"([^"]*)"/g)].map((x) => x[1]));
    else assert.fail(`unexpected report line: ${line}`);
  }
  const counts = /^messages: (\d+) accepted, (\d+) rejected/m.exec(r.stdout + r.stderr);
  assert.ok(counts, `no message counts in the report:\n${r.stdout}${r.stderr}`);
  return { skipped, warned, accepted: Number(counts[1]), rejected: Number(counts[2]) };
}

async function pageReading(text) {
  const { loadMimik } = await import(pathToFileURL(path.join(webDir, 'mimik.mjs')));
  const face = (await loadMimik()).open(readFileSync(samplePath));
  const channels = channelsOf(face.fields);
  const follower = new WeightsFollower(face.fields.length);
  const skipped = [];
  const warned = new Map();
  let accepted = 0;
  forEachMessageLine(text, (message, line) => {
    try {
      const parsed = parseWeightsMessage(message, channels, face.fields.length);
      const warning = follower.receive(parsed, 0);
      ++accepted;
      if (warning) warned.set(line, [...warning.matchAll(/"([^"]*)"/g)].map((x) => x[1]));
    } catch (e) {
      skipped.push(line);
    }
  });
  face.close();
  return { skipped, warned, accepted, rejected: skipped.length };
}

test('the page accepts and skips the lines mimik-conference does, and warns about the same names', async () => {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'mimik-parity-'));
  try {
    const file = path.join(dir, 'messages.ndjson');
    const text = `${LINES.join('\n')}\n`;
    writeFileSync(file, text);
    const c = conferenceReading(file);
    const p = await pageReading(text);
    const show = (lines) => lines.map((n) => `${n}: ${LINES[n - 1]}`).join('\n');
    assert.deepEqual(p.skipped, c.skipped,
      `skipped by the page only:\n${show(p.skipped.filter((n) => !c.skipped.includes(n)))}\n` +
      `skipped by mimik-conference only:\n${show(c.skipped.filter((n) => !p.skipped.includes(n)))}`);
    assert.deepEqual(p.warned, c.warned);
    assert.equal(p.accepted, c.accepted);
    assert.equal(p.rejected, c.rejected);
    console.log(`${LINES.length} lines: ${c.accepted} messages accepted, ${c.rejected} skipped, ` +
                `${c.warned.size} with unknown names, by both`);
    // The corpus has both kinds in number, so agreeing says something.
    assert.ok(c.accepted >= 10 && c.rejected >= 25, `${c.accepted} accepted, ${c.rejected} rejected`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
