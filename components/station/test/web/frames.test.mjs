// node --test: the head's frame maths (web/js/frames.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as f from '../../web/js/frames.js';

const near = (a, b, tol = 1e-9) => assert.ok(Math.abs(a - b) <= tol, `${a} != ${b}`);
const nearVec = (a, b, tol = 1e-9) => a.forEach((v, i) => near(v, b[i], tol));

test('WebXR forward, left and up become base_link x, y and z', () => {
  // A viewer turned 90° to its left in WebXR (about +Y, up) looks along WebXR -X, which is
  // base_link +y: the converted orientation must be a yaw of +90° about base_link z.
  const xr = f.quatFromAxisAngle([0, 1, 0], Math.PI / 2);
  const q = f.baseLinkFromWebXr(xr);
  nearVec(f.quatRotate(q, [1, 0, 0]), [0, 1, 0]);
  nearVec(f.quatRotate(q, [0, 0, 1]), [0, 0, 1]);
  const ypr = f.yawPitchRollFromQuat(q);
  near(ypr.yaw, Math.PI / 2);
});

test('WebXR pitch down and roll map to base_link pitch and roll with their signs', () => {
  // Looking down in WebXR: a rotation about +X (right) by -30° tips -Z towards -Y.
  const down = f.baseLinkFromWebXr(f.quatFromAxisAngle([1, 0, 0], -Math.PI / 6));
  near(f.yawPitchRollFromQuat(down).pitch, Math.PI / 6); // base_link: positive pitch looks down
  // Tilting the head to the right in WebXR: about -Z (forward) by +20°, i.e. about +Z by -20°.
  const right = f.baseLinkFromWebXr(f.quatFromAxisAngle([0, 0, 1], -0.35));
  near(f.yawPitchRollFromQuat(right).roll, 0.35); // about base_link +x: the right side goes down
});

test('the conversion maps every WebXR direction as the axis table says', () => {
  const q = f.baseLinkFromWebXr(f.quatNormalize({ w: 0.8, x: 0.3, y: -0.4, z: 0.33 }));
  const xr = f.quatNormalize({ w: 0.8, x: 0.3, y: -0.4, z: 0.33 });
  // v_base = M v_xr for any vector: rotate in WebXR, then map, equals map, then rotate.
  const M = (v) => [-v[2], -v[0], v[1]];
  for (const v of [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.3, -0.5, 0.8]])
    nearVec(f.quatRotate(q, M(v)), M(f.quatRotate(xr, v)), 1e-12);
  const back = f.webXrFromBaseLink(q);
  near(f.quatAngle(back, xr), 0, 1e-7);
});

test('yaw, pitch and roll round-trip through a quaternion', () => {
  for (const [y, p, r] of [[0.3, -0.2, 0.1], [-2.5, 0.7, -0.4], [3.0, 1.2, 2.0]]) {
    const e = f.yawPitchRollFromQuat(f.quatFromYawPitchRoll(y, p, r));
    near(e.yaw, y, 1e-9);
    near(e.pitch, p, 1e-9);
    near(e.roll, r, 1e-9);
  }
});

test('a phone held upright facing north in portrait looks north, level', () => {
  // alpha 0 (top of the device north when flat), beta 90 (upright): the back faces north.
  const head = f.headFromDevice(f.quatFromDeviceOrientation(0, 90, 0), 0);
  nearVec(f.quatRotate(head, [1, 0, 0]), [0, 1, 0], 1e-9); // forward = north (earth y)
  nearVec(f.quatRotate(head, [0, 0, 1]), [0, 0, 1], 1e-9); // up = up
});

test('a phone in landscape in a headset holder looks where its back points', () => {
  // Upright facing north, then rolled 90° counter-clockwise (screen angle 90): gamma -90 with
  // beta 0 lays it on its side; the head's up must still be the earth's up.
  const dev = f.quatMultiply(f.quatFromDeviceOrientation(0, 90, 0), f.quatFromAxisAngle([0, 0, 1], Math.PI / 2));
  const head = f.headFromDevice(dev, 90);
  nearVec(f.quatRotate(head, [1, 0, 0]), [0, 1, 0], 1e-9);
  nearVec(f.quatRotate(head, [0, 0, 1]), [0, 0, 1], 1e-9);
});

test('recentring takes the heading off and keeps the pitch', () => {
  const ref = f.quatFromYawPitchRoll(1.0, 0.2, 0);
  const q = f.quatFromYawPitchRoll(1.3, -0.3, 0.1);
  const e = f.yawPitchRollFromQuat(f.recentred(q, ref));
  near(e.yaw, 0.3, 1e-9);
  near(e.pitch, -0.3, 1e-9);
  near(e.roll, 0.1, 1e-9);
});

test('a drag right looks right, a drag down looks down, within the limits', () => {
  const limits = { yaw: 2.5, pitch: 0.7 };
  const r = f.dragToYawPitch({ yaw: 0, pitch: 0 }, 100, 50, 0.005, limits);
  near(r.yaw, -0.5);
  near(r.pitch, 0.25);
  const far = f.dragToYawPitch({ yaw: 0, pitch: 0 }, -1e6, 1e6, 0.005, limits);
  assert.deepEqual(far, { yaw: 2.5, pitch: 0.7 });
});

test('the angle between orientations ignores the sign of the quaternion', () => {
  const q = f.quatFromAxisAngle([0, 0, 1], 0.1);
  near(f.quatAngle(q, { w: -q.w, x: -q.x, y: -q.y, z: -q.z }), 0, 1e-7);
  near(f.quatAngle(q, { w: 1, x: 0, y: 0, z: 0 }), 0.1, 1e-9);
});

test('a matrix of columns gives back its quaternion in every branch', () => {
  for (const q0 of [
    f.quatFromAxisAngle([1, 0, 0], 3.0), f.quatFromAxisAngle([0, 1, 0], 3.0),
    f.quatFromAxisAngle([0, 0, 1], 3.0), f.quatFromYawPitchRoll(0.2, 0.1, -0.3),
  ]) {
    const q = f.quatFromMatrixColumns(f.quatRotate(q0, [1, 0, 0]), f.quatRotate(q0, [0, 1, 0]), f.quatRotate(q0, [0, 0, 1]));
    near(f.quatAngle(q, q0), 0, 1e-7);
  }
});
