// Driving and jogging from the keyboard (W/A/S/D, Q/E; Shift faster) and the Gamepad API, with a
// dead-man: motion only while a key or the right trigger is held (drive_logic.js: the maths and
// the pacing). Letting go, the window losing focus, or the tab going to the background all let go.
import {
  DeadManSender, driveFromKeys, fromGamepad, isDriveKey, isJogKey, jogFromKeys,
} from './drive_logic.js';

const TICK_MS = 10;

function typing(target) {
  return target && (target.tagName === 'INPUT' || target.tagName === 'TEXTAREA' || target.tagName === 'SELECT');
}

export class Drive {
  // limits(): the station's limits (welcome); canSend(): whether this page drives.
  constructor(socket, limits, canSend) {
    this.socket = socket;
    this.limits = limits;
    this.canSend = canSend;
    this.mode = 'drive'; // or 'jog' (the keys and the sticks move the arm's tool)
    this.held = new Set();
    this.shift = false;
    this.base = new DeadManSender({ vx: 0, vy: 0, wz: 0 });
    this.arm = new DeadManSender({ vx: 0, vy: 0, vz: 0, wx: 0, wy: 0, wz: 0 });
    this.listeners = [];
    this.sent = { drive: 0, arm_twist: 0 };
    window.addEventListener('keydown', (e) => this.key(e, true));
    window.addEventListener('keyup', (e) => this.key(e, false));
    window.addEventListener('blur', () => this.letGo());
    document.addEventListener('visibilitychange', () => {
      if (document.hidden) this.letGo();
    });
    setInterval(() => this.tick(), TICK_MS);
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  setMode(mode) {
    this.letGo();
    this.mode = mode;
  }

  key(e, down) {
    this.shift = e.shiftKey;
    if (typing(e.target)) return;
    const mine = this.mode === 'jog' ? isJogKey(e.code) : isDriveKey(e.code);
    if (!mine) return;
    e.preventDefault();
    if (down) this.held.add(e.code);
    else this.held.delete(e.code);
    this.tick(); // at once: key-down to cmd_vel is a latency the operator feels
  }

  letGo() {
    this.held.clear();
    this.tick();
  }

  gamepad() {
    if (!navigator.getGamepads) return null;
    for (const pad of navigator.getGamepads()) {
      if (pad && pad.connected && pad.mapping === 'standard') return pad;
    }
    return null;
  }

  tick() {
    const limits = this.limits();
    const driver = this.canSend();
    const pad = this.gamepad();
    let base = null, arm = null;
    if (driver && limits) {
      if (this.mode === 'jog') {
        arm = jogFromKeys(this.held, limits) ?? fromGamepad(pad, 'jog', limits);
      } else {
        base = driveFromKeys(this.held, this.shift, limits) ?? fromGamepad(pad, 'drive', limits);
      }
    }
    const now = performance.now() / 1000;
    const b = this.base.tick(base, now);
    if (b && this.socket.send({ type: 'drive', ...b })) ++this.sent.drive;
    const a = this.arm.tick(arm, now);
    if (a && this.socket.send({ type: 'arm_twist', ...a })) ++this.sent.arm_twist;
    if (b || a) for (const fn of this.listeners) fn(base, arm);
  }
}
