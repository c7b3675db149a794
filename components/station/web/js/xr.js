// WebXR (immersive-vr): the viewer's pose goes to the station as `head` (frames.js converts it
// from WebXR's frame to base_link), and the two eye views are drawn into the session's
// XRWebGLLayer, each eye's picture into that eye's viewport.
import { baseLinkFromWebXr } from './frames.js';

const VERTEX = `#version 300 es
in vec2 corner;
out vec2 uv;
void main() {
  uv = vec2((corner.x + 1.0) * 0.5, (1.0 - corner.y) * 0.5);
  gl_Position = vec4(corner, 0.0, 1.0);
}`;
const FRAGMENT = `#version 300 es
precision mediump float;
in vec2 uv;
uniform sampler2D picture;
out vec4 colour;
void main() { colour = texture(picture, uv); }`;

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(gl.getShaderInfoLog(shader));
  return shader;
}

// A full-viewport textured quad: the eye's picture stretched over its viewport.
class EyeRenderer {
  constructor(gl) {
    this.gl = gl;
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(gl.getProgramInfoLog(program));
    this.program = program;
    this.buffer = gl.createBuffer();
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
    this.corner = gl.getAttribLocation(program, 'corner');
    this.textures = new Map(); // stream -> {texture, seq}
  }

  texture(name, frame) {
    const gl = this.gl;
    let t = this.textures.get(name);
    if (!t) {
      t = { texture: gl.createTexture(), seq: null };
      gl.bindTexture(gl.TEXTURE_2D, t.texture);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
      this.textures.set(name, t);
    }
    gl.bindTexture(gl.TEXTURE_2D, t.texture);
    if (t.seq !== frame.seq) {
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA, gl.RGBA, gl.UNSIGNED_BYTE, frame.bitmap);
      t.seq = frame.seq;
    }
    return t.texture;
  }

  draw(name, frame, viewport) {
    const gl = this.gl;
    gl.viewport(viewport.x, viewport.y, viewport.width, viewport.height);
    gl.useProgram(this.program);
    gl.activeTexture(gl.TEXTURE0);
    this.texture(name, frame);
    gl.bindBuffer(gl.ARRAY_BUFFER, this.buffer);
    gl.enableVertexAttribArray(this.corner);
    gl.vertexAttribPointer(this.corner, 2, gl.FLOAT, false, 0, 0);
    gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);
  }
}

export class XrView {
  // onHead(q) is called with each viewer pose in base_link; video is the Video (video.js).
  constructor(button, video, onHead, onState) {
    this.button = button;
    this.video = video;
    this.onHead = onHead;
    this.onState = onState;
    this.session = null;
    this.poses = 0;
    button.hidden = true;
    if (!navigator.xr) return;
    navigator.xr
      .isSessionSupported('immersive-vr')
      .then((ok) => {
        button.hidden = !ok;
      })
      .catch(() => {});
    button.addEventListener('click', () => {
      if (this.session) this.session.end();
      else this.start().catch((e) => {
        console.warn(`WebXR: ${e.message}`);
        if (this.session) this.session.end();
      });
    });
  }

  async start() {
    const session = await navigator.xr.requestSession('immersive-vr', { optionalFeatures: ['local'] });
    this.session = session;
    const canvas = document.createElement('canvas');
    const gl = canvas.getContext('webgl2', { xrCompatible: true });
    if (!gl) throw new Error('WebXR: no WebGL2');
    // Asked for at creation; only a context that did not get it needs the (slower) call.
    if (!gl.getContextAttributes().xrCompatible && gl.makeXRCompatible) await gl.makeXRCompatible();
    const layer = new XRWebGLLayer(session, gl);
    await session.updateRenderState({ baseLayer: layer });
    const space = await session.requestReferenceSpace('local');
    const eyes = new EyeRenderer(gl);
    this.video.xrActive = true;
    this.video.setMode('xr');
    this.button.textContent = 'Leave VR';
    this.onState(true);
    session.addEventListener('end', () => {
      this.session = null;
      this.video.xrActive = false;
      this.button.textContent = 'Enter VR';
      this.onState(false);
    });
    const [leftName, rightName] = this.video.shown();
    const onFrame = (time, frame) => {
      if (!this.session) return;
      session.requestAnimationFrame(onFrame);
      const pose = frame.getViewerPose(space);
      if (!pose) return;
      const o = pose.transform.orientation;
      ++this.poses;
      this.onHead(baseLinkFromWebXr({ w: o.w, x: o.x, y: o.y, z: o.z }));
      gl.bindFramebuffer(gl.FRAMEBUFFER, layer.framebuffer);
      gl.clearColor(0, 0, 0, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      const drawn = [];
      for (const view of pose.views) {
        const name = view.eye === 'right' ? rightName : leftName;
        const picture = this.video.latest(name);
        const viewport = layer.getViewport(view);
        if (!picture || !viewport) continue;
        eyes.draw(name, picture, viewport);
        drawn.push([name, picture]);
      }
      for (const [name, picture] of drawn) this.video.painted(name, picture);
    };
    session.requestAnimationFrame(onFrame);
  }
}
