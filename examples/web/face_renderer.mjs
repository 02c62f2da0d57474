// face_renderer.mjs - draws a mimik face with WebGL2: the blended positions
// and normals streamed from the WebAssembly module's memory each frame
// (bufferSubData straight from the typed-array views), the file's texture,
// and the lighting of mimik_render (runtime/render/renderer.c: a key and a
// fill light in view space, a specular highlight, back faces darkened, so an
// open mouth shows its inside dark) so the page looks like the baker's
// previews. The camera frames the rest bounds as mimik_camera_frame does
// (30 degree vertical field of view, 90 % fill, looking down -z).

const VERTEX_SHADER = `#version 300 es
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_texcoord;
uniform mat4 u_view;
uniform mat4 u_projection;
out vec3 v_position;
out vec3 v_normal;
out vec2 v_texcoord;
void main() {
  vec4 p = u_view * vec4(a_position, 1.0);
  v_position = p.xyz;
  v_normal = mat3(u_view) * a_normal;
  v_texcoord = a_texcoord;
  gl_Position = u_projection * p;
}`;

const FRAGMENT_SHADER = `#version 300 es
precision highp float;
uniform vec3 u_base_color;
uniform bool u_use_texture;
uniform bool u_use_normals;
uniform sampler2D u_texture;
in vec3 v_position;
in vec3 v_normal;
in vec2 v_texcoord;
out vec4 color;
void main() {
  vec3 n;
  if (u_use_normals) {
    n = normalize(v_normal);
    if (!gl_FrontFacing) n = -n;
  } else {
    n = normalize(cross(dFdx(v_position), dFdy(v_position)));
  }
  vec3 view = normalize(-v_position);
  vec3 key = normalize(vec3(-0.45, 0.55, 0.70));
  vec3 fill = normalize(vec3(0.75, -0.10, 0.45));
  vec3 albedo = u_use_texture ? texture(u_texture, v_texcoord).rgb : u_base_color;
  float key_diffuse = max(dot(n, key), 0.0);
  float fill_diffuse = max(dot(n, fill), 0.0);
  float specular = pow(max(dot(n, normalize(key + view)), 0.0), 40.0);
  vec3 c = albedo * (0.16 + 0.78 * key_diffuse + 0.28 * fill_diffuse) + vec3(0.18 * specular);
  if (!gl_FrontFacing) c *= 0.55;
  color = vec4(min(c, vec3(1.0)), 1.0);
}`;

const SKIN_TONE = [0.86, 0.68, 0.58]; // mimik_render's colour for a face without texture
const FOV_Y_DEGREES = 30;
const FILL = 0.9;

function compile(gl, kind, source) {
  const shader = gl.createShader(kind);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    throw new Error(`face_renderer: shader: ${gl.getShaderInfoLog(shader)}`);
  }
  return shader;
}

// Column-major look-at (OpenGL convention), eye on +z of the target by default.
function viewMatrix(eye, target) {
  const f = [target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]];
  const fl = Math.hypot(...f);
  f[0] /= fl; f[1] /= fl; f[2] /= fl;
  // right = f x up(0,1,0); up = right x f
  const r = [-f[2], 0, f[0]];
  const rl = Math.hypot(...r) || 1;
  r[0] /= rl; r[2] /= rl;
  const u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  return new Float32Array([
    r[0], u[0], -f[0], 0, r[1], u[1], -f[1], 0, r[2], u[2], -f[2], 0,
    -dot(r, eye), -dot(u, eye), dot(f, eye), 1,
  ]);
}

function projectionMatrix(aspect, near, far) {
  const f = 1 / Math.tan((0.5 * FOV_Y_DEGREES * Math.PI) / 180);
  return new Float32Array([
    f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1,
    0, 0, (2 * far * near) / (near - far), 0,
  ]);
}

export class FaceRenderer {
  /** canvas: an HTMLCanvasElement; throws if WebGL2 is unavailable. */
  constructor(canvas) {
    const gl = canvas.getContext('webgl2', { antialias: true, preserveDrawingBuffer: true });
    if (!gl) throw new Error('face_renderer: this browser has no WebGL2');
    this.gl = gl;
    this.canvas = canvas;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX_SHADER));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT_SHADER));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error(`face_renderer: link: ${gl.getProgramInfoLog(program)}`);
    }
    this.program = program;
    this.uniforms = {};
    for (const name of ['u_view', 'u_projection', 'u_base_color', 'u_use_texture', 'u_use_normals', 'u_texture']) {
      this.uniforms[name] = gl.getUniformLocation(program, name);
    }
    this.background = [0.93, 0.94, 0.96, 1];
    this.face = null;
    this.yawDegrees = 0;
  }

  /** Uploads a face's static data (triangles, texcoords, texture) and frames it. */
  setFace(face) {
    const gl = this.gl;
    this.release();
    this.face = face;
    this.vao = gl.createVertexArray();
    gl.bindVertexArray(this.vao);
    const buffer = (location, size, data, usage) => {
      const b = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, b);
      gl.bufferData(gl.ARRAY_BUFFER, data, usage);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
      return b;
    };
    this.positionBuffer = buffer(0, 3, face.restPositions, gl.DYNAMIC_DRAW);
    this.normalBuffer = buffer(1, 3, face.restNormals || face.normals, gl.DYNAMIC_DRAW);
    this.hasTexture = !!(face.texture && face.texcoords);
    if (face.texcoords) {
      this.texcoordBuffer = buffer(2, 2, face.texcoords, gl.STATIC_DRAW);
    } else {
      gl.disableVertexAttribArray(2);
    }
    this.indexBuffer = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, this.indexBuffer);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, face.triangles, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    if (this.hasTexture) {
      this.texture = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, this.texture);
      gl.pixelStorei(gl.UNPACK_ALIGNMENT, 1);
      // Rows top to bottom, as the file stores them and mimik_render uploads them (v = 0 is row 0).
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGB8, face.textureWidth, face.textureHeight, 0, gl.RGB,
                    gl.UNSIGNED_BYTE, face.texture);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
    }
    this.frame();
  }

  // The camera of mimik_camera_frame over the rest bounds.
  frame() {
    const p = this.face.restPositions;
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let i = 0; i < p.length; i += 3) {
      for (let k = 0; k < 3; ++k) {
        lo[k] = Math.min(lo[k], p[i + k]);
        hi[k] = Math.max(hi[k], p[i + k]);
      }
    }
    const centre = [0, 1, 2].map((k) => 0.5 * (lo[k] + hi[k]));
    const half = [0, 1, 2].map((k) => 0.5 * (hi[k] - lo[k]));
    const yaw = (this.yawDegrees * Math.PI) / 180;
    const s = Math.sin(yaw);
    const c = Math.cos(yaw);
    const halfWidth = Math.abs(c) * half[0] + Math.abs(s) * half[2];
    const halfDepth = Math.abs(s) * half[0] + Math.abs(c) * half[2];
    const radius = Math.max(halfWidth, half[1]) || 1;
    const distance = 0.5 * halfDepth + radius / (FILL * Math.tan((0.5 * FOV_Y_DEGREES * Math.PI) / 180));
    this.eye = [centre[0] + s * distance, centre[1], centre[2] + c * distance];
    this.target = centre;
    // Depth range: the bounding sphere around the centre, with room for expressions.
    const r = Math.hypot(...half) * 1.5 + 1;
    this.near = Math.max(distance - r, distance * 1e-3);
    this.far = distance + r;
    // The matrices change only here (and the projection with the canvas's
    // shape): draw() allocates nothing.
    this.view = viewMatrix(this.eye, this.target);
    this.projection = null;
    this.projectionAspect = 0;
  }

  /** Streams the face's current positions and normals and draws; returns the draw time (ms). */
  draw() {
    const gl = this.gl;
    const face = this.face;
    const t0 = performance.now();
    const width = this.canvas.width;
    const height = this.canvas.height;
    gl.viewport(0, 0, width, height);
    const bg = this.background;
    gl.clearColor(bg[0], bg[1], bg[2], bg[3]);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    if (!face) return performance.now() - t0;
    gl.enable(gl.DEPTH_TEST);
    gl.useProgram(this.program);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.positionBuffer);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.positions);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.normalBuffer);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.normals);
    if (this.projectionAspect !== width / height) {
      this.projectionAspect = width / height;
      this.projection = projectionMatrix(this.projectionAspect, this.near, this.far);
    }
    gl.uniformMatrix4fv(this.uniforms.u_view, false, this.view);
    gl.uniformMatrix4fv(this.uniforms.u_projection, false, this.projection);
    gl.uniform3fv(this.uniforms.u_base_color, SKIN_TONE);
    gl.uniform1i(this.uniforms.u_use_texture, this.hasTexture ? 1 : 0);
    gl.uniform1i(this.uniforms.u_use_normals, 1);
    if (this.hasTexture) {
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, this.texture);
      gl.uniform1i(this.uniforms.u_texture, 0);
    }
    gl.bindVertexArray(this.vao);
    gl.drawElements(gl.TRIANGLES, face.triangleCount * 3, gl.UNSIGNED_INT, 0);
    gl.bindVertexArray(null);
    return performance.now() - t0;
  }

  /** The canvas as RGBA bytes, rows bottom to top (gl.readPixels). */
  readPixels() {
    const gl = this.gl;
    const out = new Uint8Array(this.canvas.width * this.canvas.height * 4);
    gl.readPixels(0, 0, this.canvas.width, this.canvas.height, gl.RGBA, gl.UNSIGNED_BYTE, out);
    return out;
  }

  release() {
    const gl = this.gl;
    for (const b of [this.positionBuffer, this.normalBuffer, this.texcoordBuffer, this.indexBuffer]) {
      if (b) gl.deleteBuffer(b);
    }
    if (this.vao) gl.deleteVertexArray(this.vao);
    if (this.texture) gl.deleteTexture(this.texture);
    this.positionBuffer = this.normalBuffer = this.texcoordBuffer = this.indexBuffer = null;
    this.vao = this.texture = null;
  }
}
