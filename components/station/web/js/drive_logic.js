// The operator's drive and jog commands from keys and a gamepad, and the dead-man sender that
// paces them. No DOM here (unit-tested under node).
//
// Speeds. Locomotion decelerates at 1.2 m/s² in x and y and 3.0 rad/s² in yaw (max_deceleration
// in components/locomotion/component/locomotion_component.cpp), so from v the base needs v / 1.2 s
// of ramp to stop. The operator must be able to stop within 0.3 s of letting go. Measured on the
// simulated robot (tests/browser/drive_test.mjs), the rest is about 0.1 s: ~30 ms for the page's
// zero to reach the wheels (socket, station, collision monitor, the 100 Hz loop) and ~70 ms of
// the servos' lag (a 50 ms first-order tail) until the base is under 1 cm/s. That leaves 0.2 s of
// ramp: v <= 0.24 m/s. The default is 0.2 m/s (0.17 s of ramp, ~0.27 s to rest) and 0.5 rad/s
// (0.17 s); Shift goes to 0.5 m/s and 1.2 rad/s for open floor (~0.5 s to rest: said beside the
// keys on the page). Two seconds held at 0.2 m/s, with the 0.6 m/s² ramp up (0.33 s, 3 cm),
// cover 0.36 m.
export const DRIVE_SPEEDS = {
  normal: { linear: 0.2, angular: 0.5 },
  fast: { linear: 0.5, angular: 1.2 },
};
export const JOG_SPEEDS = { linear: 0.05, angular: 0.3 };
export const SEND_PERIOD_S = 0.05; // 20 Hz while held (PROTOCOL.md)

// Keys (KeyboardEvent.code) to axes: +1 / -1 on an axis of the twist.
const DRIVE_KEYS = {
  KeyW: ['vx', 1], KeyS: ['vx', -1],
  KeyA: ['vy', 1], KeyD: ['vy', -1], // holonomic: A slides left, D right
  KeyQ: ['wz', 1], KeyE: ['wz', -1], // Q turns left (counter-clockwise), E right
};
const JOG_KEYS = {
  KeyW: ['vx', 1], KeyS: ['vx', -1],
  KeyA: ['vy', 1], KeyD: ['vy', -1],
  KeyR: ['vz', 1], KeyF: ['vz', -1],
  KeyQ: ['wz', 1], KeyE: ['wz', -1],
  KeyI: ['wy', 1], KeyK: ['wy', -1],
  KeyJ: ['wx', -1], KeyL: ['wx', 1],
};

export function isDriveKey(code) {
  return code in DRIVE_KEYS;
}
export function isJogKey(code) {
  return code in JOG_KEYS;
}

function clampAbs(v, m) {
  return Math.max(-m, Math.min(m, v));
}

// The base's twist for the held keys: {vx, vy, wz}, each within `limits` (the station's
// max_linear_speed and max_angular_speed); null when no drive key is held (the dead-man open).
export function driveFromKeys(held, fast, limits) {
  const s = fast ? DRIVE_SPEEDS.fast : DRIVE_SPEEDS.normal;
  const t = { vx: 0, vy: 0, wz: 0 };
  let any = false;
  for (const code of held) {
    const k = DRIVE_KEYS[code];
    if (!k) continue;
    any = true;
    t[k[0]] += k[1];
  }
  if (!any) return null;
  return {
    vx: clampAbs(t.vx * s.linear, limits.max_linear_speed),
    vy: clampAbs(t.vy * s.linear, limits.max_linear_speed),
    wz: clampAbs(t.wz * s.angular, limits.max_angular_speed),
  };
}

// The arm's jog twist (tool in base_link) for the held keys, or null.
export function jogFromKeys(held, limits) {
  const t = { vx: 0, vy: 0, vz: 0, wx: 0, wy: 0, wz: 0 };
  let any = false;
  for (const code of held) {
    const k = JOG_KEYS[code];
    if (!k) continue;
    any = true;
    t[k[0]] += k[1];
  }
  if (!any) return null;
  const lin = Math.min(JOG_SPEEDS.linear, limits.max_arm_linear_speed);
  const ang = Math.min(JOG_SPEEDS.angular, limits.max_arm_angular_speed);
  return {
    vx: t.vx * lin, vy: t.vy * lin, vz: t.vz * lin,
    wx: t.wx * ang, wy: t.wy * ang, wz: t.wz * ang,
  };
}

// A stick axis with its dead zone taken out and the rest rescaled to [-1, 1].
export function deadZone(v, zone = 0.15) {
  if (!Number.isFinite(v) || Math.abs(v) <= zone) return 0;
  return (Math.sign(v) * (Math.abs(v) - zone)) / (1 - zone);
}

// A gamepad in the standard mapping (axes 0/1 left stick x/y, 2/3 right stick, y down; buttons 6
// and 7 the triggers, 4 and 5 the shoulders). The right trigger is the dead-man: motion only while
// it is pressed past half. Left stick: forward/back and sideways; right stick x: turn. Left
// shoulder: fast. Returns {vx, vy, wz} or null. In jog mode (arm) the right stick y moves the tool
// up and down instead, and the result is the arm's twist.
export function fromGamepad(pad, mode, limits) {
  if (!pad || !pad.buttons || !pad.axes) return null;
  const trigger = pad.buttons[7] ? pad.buttons[7].value ?? (pad.buttons[7].pressed ? 1 : 0) : 0;
  if (!(trigger > 0.5)) return null;
  const ax = (i) => deadZone(pad.axes[i] ?? 0);
  if (mode === 'jog') {
    const lin = Math.min(JOG_SPEEDS.linear, limits.max_arm_linear_speed);
    const ang = Math.min(JOG_SPEEDS.angular, limits.max_arm_angular_speed);
    return { vx: -ax(1) * lin, vy: -ax(0) * lin, vz: -ax(3) * lin, wx: 0, wy: 0, wz: -ax(2) * ang };
  }
  const fast = !!(pad.buttons[4] && pad.buttons[4].pressed);
  const s = fast ? DRIVE_SPEEDS.fast : DRIVE_SPEEDS.normal;
  return {
    vx: clampAbs(-ax(1) * s.linear, limits.max_linear_speed),
    vy: clampAbs(-ax(0) * s.linear, limits.max_linear_speed),
    wz: clampAbs(-ax(2) * s.angular, limits.max_angular_speed),
  };
}

// The dead-man's pacing: while a command is held it goes out every SEND_PERIOD_S (and at once
// when it changes); when it is let go, exactly one zero goes out, then nothing. The station has a
// dead-man of its own (no message for 0.25 s: it publishes a zero), so a page that stops ticking
// (a tab in the background, a crash) stops the robot too.
export class DeadManSender {
  constructor(zero, period = SEND_PERIOD_S) {
    this.zero = zero;
    this.period = period;
    this.last = null; // the last command sent, null once the zero went out
    this.lastAt = -Infinity;
  }

  // `command`: what is held now (null: nothing). Returns what to send now, or null.
  tick(command, now) {
    if (command === null) {
      if (this.last === null) return null;
      this.last = null;
      this.lastAt = now;
      return { ...this.zero };
    }
    const changed = this.last === null || Object.keys(command).some((k) => command[k] !== this.last[k]);
    if (!changed && now - this.lastAt < this.period - 1e-3) return null;
    this.last = { ...command };
    this.lastAt = now;
    return { ...command };
  }

  get active() {
    return this.last !== null;
  }
}
