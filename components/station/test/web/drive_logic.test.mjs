// node --test: keys, gamepad and the dead-man's pacing (web/js/drive_logic.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as d from '../../web/js/drive_logic.js';

const limits = { max_linear_speed: 0.6, max_angular_speed: 1.5, max_arm_linear_speed: 0.1, max_arm_angular_speed: 0.5 };

test('the default speed stops the base within 0.3 s at locomotion deceleration', () => {
  const decel = 1.2; // m/s², locomotion's max_deceleration in x and y
  const pipeline = 0.1; // page -> wheels, and the servos' tail to under 1 cm/s (measured)
  assert.ok(d.DRIVE_SPEEDS.normal.linear / decel + pipeline <= 0.3);
  assert.ok(d.DRIVE_SPEEDS.normal.angular / 3.0 + pipeline <= 0.3);
  // and two seconds held move it at least 0.3 m (ramp at 0.6 m/s²)
  const v = d.DRIVE_SPEEDS.normal.linear, ramp = v / 0.6;
  assert.ok(0.5 * v * ramp + v * (2 - ramp) >= 0.3);
});

test('W forward, A left, Q counter-clockwise; opposite keys cancel; Shift is faster', () => {
  assert.deepEqual(d.driveFromKeys(new Set(['KeyW']), false, limits), { vx: 0.2, vy: 0, wz: 0 });
  assert.deepEqual(d.driveFromKeys(new Set(['KeyA', 'KeyQ']), false, limits), { vx: 0, vy: 0.2, wz: 0.5 });
  assert.deepEqual(d.driveFromKeys(new Set(['KeyD', 'KeyE', 'KeyS']), true, limits), { vx: -0.5, vy: -0.5, wz: -1.2 });
  assert.deepEqual(d.driveFromKeys(new Set(['KeyW', 'KeyS']), false, limits), { vx: 0, vy: 0, wz: 0 });
  assert.equal(d.driveFromKeys(new Set(['Space', 'KeyX']), false, limits), null);
});

test('the station limits cap the speeds', () => {
  const low = { ...limits, max_linear_speed: 0.1, max_angular_speed: 0.2 };
  assert.deepEqual(d.driveFromKeys(new Set(['KeyW', 'KeyQ']), true, low), { vx: 0.1, vy: 0, wz: 0.2 });
});

test('jog keys move the tool within the arm limits', () => {
  const t = d.jogFromKeys(new Set(['KeyR', 'KeyL']), { ...limits, max_arm_linear_speed: 0.02 });
  assert.deepEqual(t, { vx: 0, vy: 0, vz: 0.02, wx: 0.3, wy: 0, wz: 0 });
  assert.equal(d.jogFromKeys(new Set(), limits), null);
});

test('the gamepad moves only while the right trigger is held past half', () => {
  const pad = (trigger, axes, fast = false) => ({
    axes, buttons: Array.from({ length: 16 }, (_, i) => ({ value: i === 7 ? trigger : 0, pressed: i === 4 ? fast : i === 7 && trigger > 0.5 })),
  });
  assert.equal(d.fromGamepad(pad(0.3, [0, -1, 0, 0]), 'drive', limits), null);
  assert.deepEqual(d.fromGamepad(pad(0.9, [0, -1, 0.1, 0]), 'drive', limits), { vx: 0.2, vy: -0, wz: -0 });
  const turn = d.fromGamepad(pad(1, [0, 0, 1, 0], true), 'drive', limits);
  assert.ok(Math.abs(turn.wz + 1.2) < 1e-12);
  const jog = d.fromGamepad(pad(1, [0, 0, 0, -1]), 'jog', limits);
  assert.ok(Math.abs(jog.vz - 0.05) < 1e-12);
});

test('the dead zone is taken out and the rest rescaled', () => {
  assert.equal(d.deadZone(0.1), 0);
  assert.equal(d.deadZone(1), 1);
  assert.ok(Math.abs(d.deadZone(-0.575) + 0.5) < 1e-12);
  assert.equal(d.deadZone(NaN), 0);
});

test('held commands go out at 20 Hz and on change, one zero at release, then nothing', () => {
  const zero = { vx: 0, vy: 0, wz: 0 };
  const s = new d.DeadManSender(zero);
  const w = { vx: 0.2, vy: 0, wz: 0 };
  const sent = [];
  for (let t = 0; t <= 1.0001; t += 0.01) {
    const cmd = t < 0.5 ? w : t < 0.7 ? { ...w, wz: 0.6 } : null;
    const out = s.tick(cmd, t);
    if (out) sent.push([Math.round(t * 100), out]);
  }
  const times = sent.map(([t]) => t);
  // 0, 5, ..., 45 held; 50 the change; 55, 60, 65; 70 the zero; nothing after.
  assert.deepEqual(times, [0, 5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 55, 60, 65, 70]);
  assert.deepEqual(sent.at(-1)[1], zero);
  assert.equal(s.active, false);
  assert.equal(s.tick(null, 2), null);
});
