// Browser tests 1 and 5 (issue 19): the page and its video; the head from a pointer drag and from
// the page's own WebXR code (with a test-only navigator.xr that supplies poses). One robot start.
import { after, afterEach, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { request } from 'node:http';
import * as h from './harness.mjs';

let robot, browser;
before(async () => {
  robot = await h.startRobot('page');
  browser = await h.launchBrowser();
});
afterEach(() => h.closePages());
after(async () => {
  await browser?.close();
  await robot?.stop();
});

// The spread of the canvas's grey levels (a uniform picture has none).
function canvasSpread() {
  const c = document.querySelector('#video');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let s = 0, s2 = 0, n = 0;
  for (let i = 0; i < d.length; i += 4 * 7) {
    const g = (d[i] + d[i + 1] + d[i + 2]) / 3;
    s += g;
    s2 += g * g;
    ++n;
  }
  const mean = s / n;
  return { mean, sd: Math.sqrt(Math.max(0, s2 / n - mean * mean)), width: c.width, height: c.height };
}

const deg = (r) => (r * 180) / Math.PI;

// The angle between two quaternions {w, x, y, z}, rad.
function angle(a, b) {
  const d = Math.abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
  return 2 * Math.acos(Math.min(1, d));
}

test('a wrong token is refused and the page says so', async () => {
  const status = await new Promise((resolve, reject) => {
    const req = request(`${robot.base}/ws?token=wrong`, {
      headers: { Connection: 'Upgrade', Upgrade: 'websocket', 'Sec-WebSocket-Version': '13', 'Sec-WebSocket-Key': 'dGhlIHNhbXBsZSBub25jZQ==' },
    });
    req.on('response', (r) => {
      r.resume();
      resolve(r.statusCode);
    });
    req.on('upgrade', () => resolve(101));
    req.on('error', reject);
    req.end();
  });
  assert.equal(status, 403);
  const context = await browser.newContext();
  const page = await context.newPage();
  await page.goto(`${robot.base}/?token=wrong`);
  await page.waitForFunction(() => document.querySelector('#link').textContent.includes('refused'), null, { timeout: 10000 });
  await h.screenshot(page, 'wrong_token');
  assert.equal(await page.evaluate(() => window.mavi.socket.open), false);
  await context.close();
});

test('the page loads with no console error and shows moving video at 25 fps or more', async () => {
  const page = await h.openPage(browser, robot);
  await page.waitForFunction(() => window.mavi.video.paints >= 30, null, { timeout: 30000 });
  await h.sleep(3); // the rate meter's window (2 s) full of steady frames
  const one = await page.evaluate(() => window.mavi.video.stats());
  const picture = await page.evaluate(canvasSpread);
  console.log(`one eye: ${one.fps.toFixed(1)} fps, capture to paint p50 ${(one.latency_p50 * 1000).toFixed(0)} ms, grey ${picture.mean.toFixed(0)} ± ${picture.sd.toFixed(1)}`);
  assert.ok(one.fps >= 25, `one eye at ${one.fps.toFixed(1)} fps`);
  assert.ok(picture.sd > 5, `a uniform picture (grey ${picture.mean} ± ${picture.sd})`);
  // Side by side: both eyes, each at the rate.
  await page.selectOption('#video-mode', 'stereo');
  await page.waitForFunction(() => document.querySelector('#video').width >= 2 * document.querySelector('#video').height, null, { timeout: 10000 });
  await h.sleep(3);
  const both = await page.evaluate(() => window.mavi.video.stats());
  console.log(`side by side: ${both.fps.toFixed(1)} fps (the slower eye)`);
  assert.ok(both.fps >= 25, `side by side at ${both.fps.toFixed(1)} fps`);
  assert.ok((await page.evaluate(canvasSpread)).sd > 5);
  await page.waitForFunction(() => document.querySelector('#state-devices').children.length > 0, null, { timeout: 10000 });
  await h.screenshot(page, 'station_page');
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test('a pointer drag on the video turns the head, and ptru/state follows within 2 degrees', async () => {
  const page = await h.openPage(browser, robot);
  const box = await page.locator('#video').boundingBox();
  const cx = box.x + box.width / 2, cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx - 150, cy + 60, { steps: 15 }); // look left and down
  await page.mouse.up();
  const want = await page.evaluate(() => window.mavi.head.q);
  const yawPitch = await page.evaluate(() => window.mavi.head.yawPitch);
  assert.ok(Math.abs(yawPitch.yaw - 0.6) < 0.01 && Math.abs(yawPitch.pitch - 0.24) < 0.01, JSON.stringify(yawPitch));
  const hmd = await robot.probe.waitFor('hmd/orientation', (m) => angle(m, want) < 1e-3, 5, 'the drag on hmd/orientation');
  const state = await robot.probe.waitFor('ptru/state', (m) => m.t > hmd.t && angle(m.actual, want) < (2 * Math.PI) / 180, 10,
    'ptru/state within 2 degrees of the drag');
  console.log(`ptru/state: pan ${deg(state.pan).toFixed(1)}°, tilt ${deg(state.tilt).toFixed(1)}°, ` +
    `${deg(angle(state.actual, want)).toFixed(2)}° from the drag, ${(state.t - hmd.t).toFixed(2)} s after it left`);
  // It stays there (the head holds once the samples stop).
  await h.sleep(1);
  assert.ok(angle(robot.probe.latest('ptru/state').actual, want) < (2 * Math.PI) / 180);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

// A navigator.xr that only supplies poses: an immersive-vr session whose frames carry the viewer's
// orientation from window.__xrPose (WebXR's frame), two views, and a layer whose viewports split
// the WebGL canvas in halves. After each frame it reads the centre pixel of each half, so that the
// test sees whether the page drew its eye views into the layer.
function xrStandIn() {
  window.__xrPose = { x: 0, y: 0, z: 0, w: 1 };
  window.__xrDrawn = { frames: 0, lit: [0, 0] };
  class XRWebGLLayer {
    constructor(session, gl) {
      this.gl = gl;
      this.framebuffer = null; // the canvas's own
      gl.canvas.width = 640;
      gl.canvas.height = 240;
      window.__xrGl = gl;
    }
    getViewport(view) {
      return { x: view.eye === 'left' ? 0 : 320, y: 0, width: 320, height: 240 };
    }
  }
  window.XRWebGLLayer = XRWebGLLayer;
  // The device's side of an XR-compatible context (without an XR device Chromium never
  // resolves makeXRCompatible).
  WebGL2RenderingContext.prototype.makeXRCompatible = () => Promise.resolve();
  const views = [{ eye: 'left' }, { eye: 'right' }];
  const session = {
    ended: false,
    listeners: {},
    renderState: null,
    addEventListener(type, fn) { (this.listeners[type] ??= []).push(fn); },
    updateRenderState(s) { this.renderState = s; return Promise.resolve(); },
    requestReferenceSpace() { return Promise.resolve({ type: 'local' }); },
    requestAnimationFrame(cb) {
      requestAnimationFrame((t) => {
        if (this.ended) return;
        cb(t, { getViewerPose: () => ({ transform: { orientation: { ...window.__xrPose } }, views }) });
        const gl = this.renderState && this.renderState.baseLayer && this.renderState.baseLayer.gl;
        if (!gl) return;
        const px = new Uint8Array(4);
        [[160, 120], [480, 120]].forEach(([x, y], i) => {
          gl.readPixels(x, y, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, px);
          if (px[0] + px[1] + px[2] > 0) ++window.__xrDrawn.lit[i];
        });
        ++window.__xrDrawn.frames;
      });
      return 1;
    },
    end() { this.ended = true; (this.listeners.end ?? []).forEach((fn) => fn()); return Promise.resolve(); },
  };
  Object.defineProperty(navigator, 'xr', {
    value: {
      isSessionSupported: (mode) => Promise.resolve(mode === 'immersive-vr'),
      requestSession: () => Promise.resolve(session),
    },
  });
}

// The quaternion of a yaw about z, then a pitch about the new y (base_link), built here without
// the page's code: what the page must send for a given WebXR pose.
function yawPitch(yaw, pitch) {
  const qz = { w: Math.cos(yaw / 2), x: 0, y: 0, z: Math.sin(yaw / 2) };
  const qy = { w: Math.cos(pitch / 2), x: 0, y: Math.sin(pitch / 2), z: 0 };
  return {
    w: qz.w * qy.w, x: -qz.z * qy.y, y: qz.w * qy.y, z: qz.z * qy.w,
  };
}

test("the page's WebXR code sends the stand-in's viewer pose, converted to base_link, and draws both eyes", async () => {
  const page = await h.openPage(browser, robot, { initScript: xrStandIn });
  await page.waitForSelector('#xr-enter:not([hidden])', { timeout: 10000 });
  // WebXR: a viewer turned 30° to the left (about WebXR's +Y, up) and looking 10° down (about its
  // +X, right, by -10°): q = Ry(30°) Rx(-10°), given as WebXR's {x, y, z, w}.
  const cases = [
    { yaw: 30, pitch: 10 },
    { yaw: -20, pitch: -15 },
  ];
  const rad = Math.PI / 180;
  const xrPose = ({ yaw, pitch }) => {
    const a = yaw * rad / 2, b = -pitch * rad / 2;
    // Ry(a) Rx(b) = (cos a cos b, cos a sin b, sin a cos b, -sin a sin b) as (w, x, y, z)
    return { w: Math.cos(a) * Math.cos(b), x: Math.cos(a) * Math.sin(b), y: Math.sin(a) * Math.cos(b), z: -Math.sin(a) * Math.sin(b) };
  };
  await page.evaluate((pose) => { window.__xrPose = pose; }, xrPose(cases[0]));
  await page.click('#xr-enter');
  await page.waitForFunction(() => window.mavi.xr.session !== null && window.mavi.xr.poses > 10, null, { timeout: 10000 });
  for (const c of cases) {
    await page.evaluate((pose) => { window.__xrPose = pose; }, xrPose(c));
    const want = yawPitch(c.yaw * rad, c.pitch * rad);
    const got = await robot.probe.waitFor('hmd/orientation', (m) => angle(m, want) < 0.5 * rad, 5,
      `hmd/orientation for yaw ${c.yaw}°, pitch ${c.pitch}° down`);
    console.log(`XR yaw ${c.yaw}°, pitch ${c.pitch}°: hmd/orientation ${JSON.stringify({ w: got.w, x: got.x, y: got.y, z: got.z })}, ` +
      `${deg(angle(got, want)).toFixed(3)}° off`);
  }
  await h.sleep(1);
  const drawn = await page.evaluate(() => window.__xrDrawn);
  console.log(`XR frames ${drawn.frames}; lit left ${drawn.lit[0]}, right ${drawn.lit[1]}`);
  assert.ok(drawn.lit[0] > 10 && drawn.lit[1] > 10, `eye views not drawn: ${JSON.stringify(drawn)}`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
