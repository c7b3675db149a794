// Orientation maths of the head: quaternions, WebXR's frame to base_link, the phone's
// DeviceOrientation and a pointer drag as a head orientation. No DOM here (unit-tested under node).
//
// Quaternions are {w, x, y, z}, Hamilton convention, rotating vectors of the moving frame (the
// head) into the fixed frame (base_link): v_fixed = q v_head q*.

export function quatMultiply(a, b) {
  return {
    w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
    x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
    y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
    z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
  };
}

export function quatConjugate(q) {
  return { w: q.w, x: -q.x, y: -q.y, z: -q.z };
}

export function quatNormalize(q) {
  const n = Math.hypot(q.w, q.x, q.y, q.z);
  if (!(n > 0) || !Number.isFinite(n)) return { w: 1, x: 0, y: 0, z: 0 };
  return { w: q.w / n, x: q.x / n, y: q.y / n, z: q.z / n };
}

export function quatFromAxisAngle(axis, angle) {
  const s = Math.sin(angle / 2);
  return { w: Math.cos(angle / 2), x: axis[0] * s, y: axis[1] * s, z: axis[2] * s };
}

// v rotated by q (q v q*), expanded: v + 2w (u × v) + 2 u × (u × v), u = (x, y, z).
export function quatRotate(q, v) {
  const [vx, vy, vz] = v;
  const cx = q.y * vz - q.z * vy, cy = q.z * vx - q.x * vz, cz = q.x * vy - q.y * vx;
  const dx = q.y * cz - q.z * cy, dy = q.z * cx - q.x * cz, dz = q.x * cy - q.y * cx;
  return [vx + 2 * (q.w * cx + dx), vy + 2 * (q.w * cy + dy), vz + 2 * (q.w * cz + dz)];
}

// The angle between two orientations, rad in [0, π] (q and -q are the same orientation).
export function quatAngle(a, b) {
  const d = Math.abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z);
  return 2 * Math.acos(Math.min(1, d));
}

// Z-Y-X (yaw about z, then pitch about the new y, then roll about the new x): q = qz qy qx.
export function quatFromYawPitchRoll(yaw, pitch, roll) {
  return quatMultiply(
    quatMultiply(quatFromAxisAngle([0, 0, 1], yaw), quatFromAxisAngle([0, 1, 0], pitch)),
    quatFromAxisAngle([1, 0, 0], roll),
  );
}

// The yaw, pitch, roll (Z-Y-X) of q, rad; pitch in [-π/2, π/2].
export function yawPitchRollFromQuat(q) {
  const { w, x, y, z } = q;
  const yaw = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  const pitch = Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x))));
  const roll = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  return { yaw, pitch, roll };
}

// WebXR's reference spaces and viewer are right-handed with -Z forward, +Y up, +X right. base_link
// (REP 103) has x forward, y left, z up. The same physical direction, written in both:
//   forward: base +x  = xr -z      left: base +y = xr -x      up: base +z = xr +y
// so a vector maps as v_base = M v_xr with
//       | 0  0 -1 |
//   M = |-1  0  0 |      (det M = +1: a rotation, not a mirror)
//       | 0  1  0 |
// The viewer's orientation in WebXR is R_xr (viewer axes -> reference axes, both in WebXR's
// convention). Written with base_link's convention on both sides it is R = M R_xr Mᵀ. For a
// quaternion q_xr = (w, u) that conjugation by the rotation M keeps w and rotates the axis:
// q = (w, M u) = (w, -u_z, -u_x, u_y). The reference space's forward at the session's start is
// taken as the robot's forward (the operator faces the robot's view when entering).
export function baseLinkFromWebXr(q) {
  return quatNormalize({ w: q.w, x: -q.z, y: -q.x, z: q.y });
}

// The inverse of baseLinkFromWebXr (u_xr = Mᵀ u): for tests and the XR stand-in.
export function webXrFromBaseLink(q) {
  return { w: q.w, x: -q.y, y: q.z, z: -q.x };
}

const DEG = Math.PI / 180;

// DeviceOrientation (W3C): the device frame (x right of the screen, y up the screen, z out of the
// screen) in the earth frame (x east, y north, z up) is R = Rz(alpha) Rx(beta) Ry(gamma), angles
// in degrees. Returns that rotation as a quaternion.
export function quatFromDeviceOrientation(alpha, beta, gamma) {
  return quatMultiply(
    quatMultiply(quatFromAxisAngle([0, 0, 1], alpha * DEG), quatFromAxisAngle([1, 0, 0], beta * DEG)),
    quatFromAxisAngle([0, 1, 0], gamma * DEG),
  );
}

// The user's head in the earth frame with base_link's convention (x where the user looks, z up the
// user's view), from the device's orientation: the phone sits in a headset holder, its back camera
// side facing away from the user, so the user looks along the device's -z; the picture's up is the
// device's +y turned by the screen's orientation angle (screen.orientation.angle, degrees counter-
// clockwise of the device: the picture's up is Rz(-angle) y_device). Head axes in device
// coordinates: forward f = -z, up u = Rz(-angle) y, left l = u × f. With those three as the
// columns of H (head -> device), the head in the earth frame is R_device H.
export function headFromDevice(qDevice, screenAngleDeg) {
  const a = -screenAngleDeg * DEG;
  const f = [0, 0, -1];
  const u = [-Math.sin(a), Math.cos(a), 0];
  const l = [u[1] * f[2] - u[2] * f[1], u[2] * f[0] - u[0] * f[2], u[0] * f[1] - u[1] * f[0]];
  const h = quatFromMatrixColumns(f, l, u);
  return quatNormalize(quatMultiply(qDevice, h));
}

// The quaternion of the rotation matrix whose columns are c0, c1, c2 (Shepperd's method: take the
// largest of w, x, y, z from the trace or a diagonal element, for accuracy).
export function quatFromMatrixColumns(c0, c1, c2) {
  const m00 = c0[0], m10 = c0[1], m20 = c0[2];
  const m01 = c1[0], m11 = c1[1], m21 = c1[2];
  const m02 = c2[0], m12 = c2[1], m22 = c2[2];
  const t = m00 + m11 + m22;
  let q;
  if (t > 0) {
    const s = 2 * Math.sqrt(1 + t);
    q = { w: s / 4, x: (m21 - m12) / s, y: (m02 - m20) / s, z: (m10 - m01) / s };
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    q = { w: (m21 - m12) / s, x: s / 4, y: (m01 + m10) / s, z: (m02 + m20) / s };
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    q = { w: (m02 - m20) / s, x: (m01 + m10) / s, y: s / 4, z: (m12 + m21) / s };
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    q = { w: (m10 - m01) / s, x: (m02 + m20) / s, y: (m12 + m21) / s, z: s / 4 };
  }
  return quatNormalize(q);
}

// The head relative to where the user looked at `reference` (a recentre): only the reference's
// heading is taken off, so that looking up stays looking up. q_rel = Rz(-yaw_ref) q.
export function recentred(q, reference) {
  const { yaw } = yawPitchRollFromQuat(reference);
  return quatNormalize(quatMultiply(quatFromAxisAngle([0, 0, 1], -yaw), q));
}

// A pointer drag on the video as a head orientation, like moving a camera by its picture: dragging
// right looks right (yaw falls: z is up, so yaw is counter-clockwise), dragging down looks down
// (pitch about base_link's y, which points left: a positive pitch tips the line of sight down).
// `radPerPixel` sets the gain; yaw and pitch are clamped to `limits` {yaw, pitch} (rad).
export function dragToYawPitch(start, dxPixels, dyPixels, radPerPixel, limits) {
  const clamp = (v, m) => Math.max(-m, Math.min(m, v));
  return {
    yaw: clamp(start.yaw - dxPixels * radPerPixel, limits.yaw),
    pitch: clamp(start.pitch + dyPixels * radPerPixel, limits.pitch),
  };
}
