// The head without a headset: a pointer drag on the video (desktop) or the phone's
// DeviceOrientation (a phone in a headset holder); in WebXR, xr.js feeds the same sender. Each
// orientation goes to the station as `head` (base_link, stamped on the station's clock).
import {
  dragToYawPitch, headFromDevice, quatFromDeviceOrientation, quatFromYawPitchRoll, recentred,
} from './frames.js';

const MIN_PERIOD_S = 1 / 60; // the PTRU takes HMD samples at 60-90 Hz
// Once the head has been moved, its orientation keeps going out at this rate while the page drives,
// as a headset's would: the PTRU predicts from the samples' motion, and a stream that stopped
// mid-drag would leave the head where the last velocity pointed.
const HOLD_PERIOD_S = 1 / 30;
// The PTRU's joint limits (params/mavi.urdf: pan ±2.8, tilt ±0.8 rad), a little inside.
const LIMITS = { yaw: 2.7, pitch: 0.75 };
const RAD_PER_PIXEL = 0.004;

export class Head {
  // canSend(): whether this page drives (only the driver's head messages are taken).
  constructor(surface, socket, clock, canSend) {
    this.socket = socket;
    this.clock = clock;
    this.canSend = canSend;
    this.q = { w: 1, x: 0, y: 0, z: 0 };
    this.yawPitch = { yaw: 0, pitch: 0 };
    this.lastSent = -Infinity;
    this.pendingTimer = null;
    this.source = 'pointer';
    this.sent = 0;
    this.listeners = [];
    this.deviceReference = null;
    this.moved = false;
    this.setupPointer(surface);
    setInterval(() => {
      if (this.moved && performance.now() / 1000 - this.lastSent >= HOLD_PERIOD_S - 0.002) this.send();
    }, HOLD_PERIOD_S * 1000);
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  // A new head orientation (base_link), sent at most at 60 Hz; the newest one always goes out.
  set(q, source) {
    this.q = q;
    this.moved = true;
    this.source = source;
    for (const fn of this.listeners) fn(q, source);
    const now = performance.now() / 1000;
    const wait = this.lastSent + MIN_PERIOD_S - now;
    if (wait <= 0) {
      this.send();
    } else if (!this.pendingTimer) {
      this.pendingTimer = setTimeout(() => {
        this.pendingTimer = null;
        this.send();
      }, wait * 1000);
    }
  }

  send() {
    if (!this.canSend() || !this.clock.sync.synced) return;
    const q = this.q;
    if (this.socket.send({ type: 'head', qw: q.w, qx: q.x, qy: q.y, qz: q.z, stamp: this.clock.now() })) {
      this.lastSent = performance.now() / 1000;
      ++this.sent;
    }
  }

  setupPointer(surface) {
    let drag = null;
    surface.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      surface.setPointerCapture(e.pointerId);
      drag = { x: e.clientX, y: e.clientY, start: { ...this.yawPitch } };
      e.preventDefault();
    });
    surface.addEventListener('pointermove', (e) => {
      if (!drag) return;
      this.yawPitch = dragToYawPitch(drag.start, e.clientX - drag.x, e.clientY - drag.y, RAD_PER_PIXEL, LIMITS);
      this.set(quatFromYawPitchRoll(this.yawPitch.yaw, this.yawPitch.pitch, 0), 'pointer');
    });
    const end = () => {
      drag = null;
    };
    surface.addEventListener('pointerup', end);
    surface.addEventListener('pointercancel', end);
    surface.addEventListener('dblclick', () => this.centre());
  }

  // Looks straight ahead again (and, with the phone, takes where it looks now as ahead).
  centre() {
    this.yawPitch = { yaw: 0, pitch: 0 };
    this.deviceReference = null;
    this.set({ w: 1, x: 0, y: 0, z: 0 }, this.source);
  }

  // Starts following the phone's orientation (iOS asks the user first: call from a click).
  async useDeviceOrientation() {
    if (typeof DeviceOrientationEvent !== 'undefined' && DeviceOrientationEvent.requestPermission) {
      const answer = await DeviceOrientationEvent.requestPermission();
      if (answer !== 'granted') throw new Error('device orientation was not allowed');
    }
    window.addEventListener('deviceorientation', (e) => {
      if (e.alpha === null || e.beta === null || e.gamma === null) return;
      const angle = (screen.orientation && screen.orientation.angle) || 0;
      const earth = headFromDevice(quatFromDeviceOrientation(e.alpha, e.beta, e.gamma), angle);
      // Ahead is where the user looked at the first sample (or at the last centre()).
      if (!this.deviceReference) this.deviceReference = earth;
      this.set(recentred(earth, this.deviceReference), 'phone');
    });
  }
}
