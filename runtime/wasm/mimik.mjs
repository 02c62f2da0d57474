// mimik.mjs - the mimik runtime in a page or in node: hands a .mimik file's
// bytes to the C loader (compiled to WebAssembly) and exposes the face as
// typed-array views over the module's memory.
//
//   import { loadMimik } from './mimik.mjs';
//   const mimik = await loadMimik();                 // mimik.wasm next to this file
//   const face = mimik.open(await (await fetch('face.mimik')).arrayBuffer());
//   face.setWeight('happiness', 0.7);                // or face.weights[i] = ...
//   face.blend();                                    // every frame: allocates nothing
//   gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.positions);
//   face.close();
//
// No copies per frame: weights, positions and normals are Float32Array views
// onto the buffers the C side blends into. A view is valid until the module's
// memory grows (only open() allocates) or the face is closed; the getters
// return a fresh view after growth, so read them through the face each frame
// rather than keeping them across an open().
//
// The file is untrusted input: the C loader validates every offset, count
// and checksum; a bad file throws a MimikError naming the result code.

// mimik_field_kind, in order.
const KINDS = ['emotion', 'muscle', 'action_unit', 'muscle_force', 'blendshape'];
const SIMD = { auto: 0, scalar: 1, sse2: 2, 'avx2+fma': 3, neon: 4, 'wasm-simd128': 5 };
const NORMALS = { none: 0, recompute: 1, blend: 2 };
// blend()'s default options: one object, so a frame's blend() creates none.
const NO_OPTIONS = Object.freeze({});
const RESULT_NAMES = [
  'MIMIK_SUCCESS', 'MIMIK_ERROR_INVALID_ARGUMENT', 'MIMIK_ERROR_OUT_OF_MEMORY', 'MIMIK_ERROR_IO',
  'MIMIK_ERROR_BAD_MAGIC', 'MIMIK_ERROR_UNSUPPORTED_VERSION', 'MIMIK_ERROR_TRUNCATED',
  'MIMIK_ERROR_CHECKSUM_MISMATCH', 'MIMIK_ERROR_MALFORMED', 'MIMIK_ERROR_TRAILING_DATA',
  'MIMIK_ERROR_MISSING_SECTION', 'MIMIK_ERROR_UNSUPPORTED_ENCODING', 'MIMIK_ERROR_NOT_FOUND',
  'MIMIK_ERROR_UNSUPPORTED',
];

// A minimal module whose one function returns a v128 constant: it validates
// only where the engine has WebAssembly SIMD128.
const SIMD_PROBE = new Uint8Array([
  0x00, 0x61, 0x73, 0x6d, 0x01, 0x00, 0x00, 0x00, // magic, version 1
  0x01, 0x05, 0x01, 0x60, 0x00, 0x01, 0x7b, // type section: () -> v128
  0x03, 0x02, 0x01, 0x00, // function section: one function of type 0
  0x0a, 0x16, 0x01, 0x14, 0x00, 0xfd, 0x0c, // code: no locals, v128.const
  0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x0b,
]);

/** True if this engine runs WebAssembly SIMD128. */
export function hasSimd128() {
  return typeof WebAssembly === 'object' && WebAssembly.validate(SIMD_PROBE);
}

/** A failure of the loader or the blend, with the runtime's result code. */
export class MimikError extends Error {
  constructor(code, what, reason) {
    super(`${what}: ${RESULT_NAMES[code] || `result ${code}`} (${reason})`);
    this.name = 'MimikError';
    this.code = code;
    this.codeName = RESULT_NAMES[code] || `result ${code}`;
  }
}

function toBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new TypeError('mimik: expected the file bytes as an ArrayBuffer or a typed array');
}

async function fetchBytes(url) {
  if (typeof process === 'object' && process.versions?.node && url.protocol === 'file:') {
    const { readFile } = await import('node:fs/promises');
    return readFile(url);
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`mimik: ${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/**
 * Instantiates the runtime. options:
 *   wasm       the module's bytes (ArrayBuffer / typed array) or a URL;
 *              default: mimik.wasm next to this file, mimik-scalar.wasm
 *              where the engine lacks SIMD128
 *   simd       false: use mimik-scalar.wasm even where SIMD128 exists
 * Returns { open(bytes), simdBest, simdSupported(name), build }.
 */
export async function loadMimik(options = {}) {
  let wasm = options.wasm;
  const simd = options.simd !== false && hasSimd128();
  if (wasm === undefined) wasm = new URL(simd ? 'mimik.wasm' : 'mimik-scalar.wasm', import.meta.url);
  if (typeof wasm === 'string' || wasm instanceof URL) wasm = await fetchBytes(new URL(wasm, import.meta.url));
  const imports = {
    // Called after memory.grow; the faces' getters notice the new buffer themselves.
    env: { emscripten_notify_memory_growth() {} },
  };
  const { instance } = await WebAssembly.instantiate(toBytes(wasm), imports);
  const c = instance.exports;
  if (c._initialize) c._initialize();
  return new Runtime(c, c.memory);
}

const decoder = new TextDecoder('utf-8');

class Runtime {
  constructor(c, memory) {
    this.c = c;
    this.memory = memory;
    this.simdBest = this.string(c.mimik_simd_name(c.mimik_simd_best()));
  }

  u8() { return new Uint8Array(this.memory.buffer); }

  string(ptr) {
    if (!ptr) return null;
    const heap = this.u8();
    let end = ptr;
    while (heap[end] !== 0) ++end;
    return decoder.decode(heap.subarray(ptr, end));
  }

  resultString(code) { return this.string(this.c.mimik_result_string(code)); }

  /** True if this build and engine run the named path ('scalar', 'wasm-simd128', ...). */
  simdSupported(name) {
    return name in SIMD && this.c.mimik_simd_supported(SIMD[name]) === 1;
  }

  /** Validates and loads a .mimik file; throws MimikError on a bad file. */
  open(data) {
    const bytes = toBytes(data);
    const c = this.c;
    if (bytes.length === 0) throw new MimikError(6, 'mimik: open', 'the file is empty');
    const ptr = c.mimik_wasm_alloc(bytes.length);
    if (!ptr) throw new MimikError(2, 'mimik: open', `no memory for ${bytes.length} bytes`);
    this.u8().set(bytes, ptr);
    const scratch = c.mimik_wasm_alloc(4);
    if (!scratch) {
      c.mimik_wasm_free_bytes(ptr);
      throw new MimikError(2, 'mimik: open', 'no memory');
    }
    const face = c.mimik_wasm_open(ptr, bytes.length, scratch);
    const code = new Int32Array(this.memory.buffer, scratch, 1)[0];
    c.mimik_wasm_free_bytes(scratch);
    if (!face) throw new MimikError(code, 'mimik: open', this.resultString(code));
    return new Face(this, face);
  }
}

class Face {
  constructor(runtime, handle) {
    const c = runtime.c;
    this.runtime = runtime;
    this.handle = handle;
    this.avatar = c.mimik_wasm_avatar(handle);
    this.nodeCount = c.mimik_node_count(this.avatar);
    this.formatVersion = c.mimik_format_version(this.avatar);
    this.triangleCount = c.mimik_triangle_count(this.avatar);
    /** Every field: { name, kind, index (within its kind), slot (in weights) }. */
    this.fields = [];
    this.byName = new Map();
    for (let k = 0; k < KINDS.length; ++k) {
      const first = c.mimik_wasm_kind_first(handle, k);
      const count = c.mimik_field_count(this.avatar, k);
      for (let i = 0; i < count; ++i) {
        const field = { name: runtime.string(c.mimik_field_name(this.avatar, k, i)), kind: KINDS[k],
                        index: i, slot: first + i };
        this.fields.push(field);
        // Emotions first, then muscles, ...: a name that two kinds share means the earlier kind.
        if (!this.byName.has(field.name)) this.byName.set(field.name, field);
      }
    }
    this.emotions = this.fields.filter((f) => f.kind === 'emotion').map((f) => f.name);
    this.textureWidth = c.mimik_wasm_texture_width(handle);
    this.textureHeight = c.mimik_wasm_texture_height(handle);
    this.views = null;
    this.skipBelow = 0;
  }

  // Views are rebuilt when memory has grown (the old buffer is then detached).
  v() {
    const buffer = this.runtime.memory.buffer;
    if (!this.handle) throw new Error('mimik: the face is closed');
    if (this.views && this.views.buffer === buffer) return this.views;
    const c = this.runtime.c;
    const n3 = this.nodeCount * 3;
    const f32 = (ptr, count) => (ptr ? new Float32Array(buffer, ptr, count) : null);
    const tex = c.mimik_texture_rgb8(this.avatar, 0, 0);
    const metaSize = c.mimik_wasm_metadata_size(this.handle);
    this.views = {
      buffer,
      weights: f32(c.mimik_wasm_weights(this.handle), this.fields.length),
      positions: f32(c.mimik_wasm_positions(this.handle), n3),
      normals: f32(c.mimik_wasm_normals(this.handle), n3),
      restPositions: f32(c.mimik_rest_positions(this.avatar), n3),
      restNormals: f32(c.mimik_rest_normals(this.avatar), n3),
      texcoords: f32(c.mimik_texcoords(this.avatar), this.nodeCount * 2),
      triangles: new Uint32Array(buffer, c.mimik_triangles(this.avatar), this.triangleCount * 3),
      texture: tex ? new Uint8Array(buffer, tex, this.textureWidth * this.textureHeight * 3) : null,
      metadataBytes: metaSize ? new Uint8Array(buffer, c.mimik_metadata(this.avatar, 0), metaSize) : null,
    };
    return this.views;
  }

  /** One weight per field (this.fields[i].slot), all kinds; write them, then blend(). */
  get weights() { return this.v().weights; }
  /** Blended positions, nodeCount * 3 floats (mm), written by blend(). */
  get positions() { return this.v().positions; }
  /** Blended unit normals, nodeCount * 3 floats, written by blend() unless normals: 'none'. */
  get normals() { return this.v().normals; }
  get restPositions() { return this.v().restPositions; }
  /** Stored rest normals, or null. */
  get restNormals() { return this.v().restNormals; }
  /** nodeCount * 2 texture coordinates in [0, 1], or null. */
  get texcoords() { return this.v().texcoords; }
  /** triangleCount * 3 node indices, counter-clockwise seen from outside. */
  get triangles() { return this.v().triangles; }
  /** RGB8 rows top to bottom (textureWidth x textureHeight), or null. */
  get texture() { return this.v().texture; }
  /** The baker's JSON metadata, parsed (null if absent). */
  get metadata() {
    const bytes = this.v().metadataBytes;
    return bytes ? JSON.parse(decoder.decode(bytes)) : null;
  }

  /** The field called name (emotion, muscle, action unit, tracker blendshape), or undefined. */
  field(name) { return this.byName.get(name); }

  /** Sets the weight of a field by name; false if the face has no such field. */
  setWeight(name, value) {
    const field = this.byName.get(name);
    if (!field) return false;
    this.weights[field.slot] = value;
    return true;
  }

  /** All weights to 0 (the rest pose). */
  clearWeights() { this.weights.fill(0); }

  /**
   * positions = rest + sum weight * field over every field with a non-zero
   * weight, of any kinds at once (emotions, action units, tracker
   * blendshapes, muscles; mimik_blend_terms); normals as asked. options:
   *   normals    'blend' (default: rest normal + weighted normal deltas,
   *              recomputed where a weighted field has none), 'recompute', 'none'
   *   simd       'auto' (default), 'scalar', 'wasm-simd128'
   *   skipBelow  leave out fields whose largest contribution |weight| * max|u|
   *              is at most this (mm; default 0 keeps every non-zero weight):
   *              a tracker's near-zero coefficients then cost nothing
   * Allocates nothing. Throws MimikError on failure (a weight on a
   * muscle_force field: those are newtons, not displacements).
   */
  blend(options = NO_OPTIONS) {
    const normals = NORMALS[options.normals ?? 'blend'];
    const simd = SIMD[options.simd ?? 'auto'];
    const skipBelow = options.skipBelow ?? 0;
    if (normals === undefined) throw new TypeError(`mimik: unknown normals mode '${options.normals}'`);
    if (simd === undefined) throw new TypeError(`mimik: unknown SIMD path '${options.simd}'`);
    if (!this.handle) throw new Error('mimik: the face is closed');
    const c = this.runtime.c;
    if (skipBelow !== this.skipBelow) {
      if (c.mimik_wasm_set_skip_below(this.handle, skipBelow) !== 0) {
        throw new RangeError(`mimik: skipBelow must be a finite number >= 0 (mm), not ${skipBelow}`);
      }
      this.skipBelow = skipBelow;
    }
    const code = c.mimik_wasm_blend(this.handle, simd, normals);
    if (code !== 0) {
      const forces = this.fields.filter((f) => f.kind === 'muscle_force' && this.weights[f.slot] !== 0);
      const reason = code === 1 && forces.length
        ? `muscle_force fields are forces (N), not displacements: weight on ${forces[0].name}`
        : this.runtime.resultString(code);
      throw new MimikError(code, 'mimik: blend', reason);
    }
  }

  /** The decoded values of one field, by name or entry of this.fields (a new Float32Array, nodeCount * 3). */
  decodeField(nameOrField) {
    const field = typeof nameOrField === 'string' ? this.byName.get(nameOrField) : nameOrField;
    if (!field || !this.fields.includes(field)) {
      throw new MimikError(12, 'mimik: decodeField', `no field '${nameOrField?.name ?? nameOrField}'`);
    }
    const c = this.runtime.c;
    const n3 = this.nodeCount * 3;
    const ptr = c.mimik_wasm_alloc(n3 * 4);
    if (!ptr) throw new MimikError(2, 'mimik: decodeField', 'no memory');
    try {
      const code = c.mimik_field_decode(this.avatar, KINDS.indexOf(field.kind), field.index, ptr, n3);
      if (code !== 0) throw new MimikError(code, 'mimik: decodeField', this.runtime.resultString(code));
      return new Float32Array(this.runtime.memory.buffer, ptr, n3).slice();
    } finally {
      c.mimik_wasm_free_bytes(ptr);
    }
  }

  /** Frees the face; its views must not be used afterwards. */
  close() {
    if (this.handle) this.runtime.c.mimik_wasm_close(this.handle);
    this.handle = 0;
    this.views = null;
  }
}
