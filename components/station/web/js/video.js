// The video: JPEG frames from binary WebSocket frames, decoded with createImageBitmap and drawn on
// a canvas at requestAnimationFrame. Modes: one eye large (left or right), side-by-side stereo, or
// the eyes handed to the WebXR session (xr.js). After each paint the frame's capture stamp goes
// back as `painted` (the station turns it into headset/downlink_latency).
import { FRAME_VIDEO } from './protocol.js';
import { pageNow } from './clock_sync.js';
import { RateMeter, Window } from './stats.js';

export const SOURCES = {
  headset: ['headset/left', 'headset/right'],
  camera: ['stereo/left', 'stereo/right'],
};

// The streams a mode shows, for a source.
export function streamsFor(mode, source) {
  const [left, right] = SOURCES[source];
  if (mode === 'left') return [left];
  if (mode === 'right') return [right];
  return [left, right]; // stereo and xr
}

export class Video {
  constructor(canvas, socket, clock) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.socket = socket;
    this.clock = clock;
    this.mode = 'left';
    this.source = 'headset';
    this.streams = new Map(); // name -> {decoding, pending, ready, drawn, rate, latency, size}
    this.xrActive = false;
    this.paints = 0;
    socket.onBinary(FRAME_VIDEO, (frame) => this.receive(frame));
    socket.onState((state) => {
      if (state === 'open') this.subscribe();
    });
    requestAnimationFrame(() => this.paint());
  }

  setMode(mode, source = this.source) {
    this.mode = mode;
    this.source = source;
    this.subscribe();
  }

  shown() {
    return streamsFor(this.mode, this.source);
  }

  subscribe() {
    this.socket.send({ type: 'video', streams: this.shown() });
  }

  stream(name) {
    if (!this.streams.has(name)) {
      this.streams.set(name, {
        decoding: false, pending: null, ready: null, rate: new RateMeter(2), received: new RateMeter(2),
        latency: new Window(150), size: null,
      });
    }
    return this.streams.get(name);
  }

  receive(frame) {
    const { stream: name, stamp, seq, width, height } = frame.meta;
    if (typeof name !== 'string' || !Number.isFinite(stamp)) return;
    const s = this.stream(name);
    s.received.add(pageNow());
    s.size = [width, height];
    // Newest first: one frame decodes, the newest other one waits; older ones are dropped.
    s.pending = { payload: frame.payload, stamp, seq };
    if (!s.decoding) this.decode(name, s);
  }

  decode(name, s) {
    const job = s.pending;
    s.pending = null;
    s.decoding = true;
    createImageBitmap(new Blob([job.payload], { type: 'image/jpeg' }))
      .then((bitmap) => {
        if (s.ready && !s.ready.drawn) s.ready.bitmap.close();
        s.ready = { bitmap, stamp: job.stamp, seq: job.seq, drawn: false };
      })
      .catch((e) => console.warn(`video ${name}: a frame that does not decode (${e.message})`))
      .finally(() => {
        s.decoding = false;
        if (s.pending) this.decode(name, s);
      });
  }

  // The newest decoded frame of a stream not yet drawn, or null (xr.js draws these too).
  fresh(name) {
    const s = this.streams.get(name);
    return s && s.ready && !s.ready.drawn ? s.ready : null;
  }

  // The newest decoded frame of a stream, drawn or not.
  latest(name) {
    const s = this.streams.get(name);
    return s && s.ready ? s.ready : null;
  }

  // After a frame was put on the screen: counts it and reports its capture stamp.
  painted(name, frame) {
    if (frame.drawn) return;
    frame.drawn = true;
    const s = this.stream(name);
    const now = pageNow();
    s.rate.add(now);
    ++this.paints;
    if (!this.clock.sync.synced) return;
    const paint = this.clock.sync.toStation(now);
    s.latency.add(paint - frame.stamp);
    this.socket.send({ type: 'painted', stream: name, stamp: frame.stamp, paint });
  }

  paint() {
    requestAnimationFrame(() => this.paint());
    if (this.xrActive) return;
    const names = this.shown();
    const frames = names.map((n) => this.latest(n));
    if (!frames.some((f) => f && !f.drawn)) return;
    const w = Math.max(...frames.map((f) => (f ? f.bitmap.width : 0)));
    const h = Math.max(...frames.map((f) => (f ? f.bitmap.height : 0)));
    if (!w || !h) return;
    const cw = w * names.length;
    if (this.canvas.width !== cw || this.canvas.height !== h) {
      this.canvas.width = cw;
      this.canvas.height = h;
    }
    frames.forEach((f, i) => {
      if (f) this.ctx.drawImage(f.bitmap, i * w, 0, w, h);
    });
    frames.forEach((f, i) => {
      if (f) this.painted(names[i], f);
    });
  }

  // {fps, latency_p50, latency_p95} of the shown streams (the slowest one's rate), s.
  stats() {
    const now = pageNow();
    const shown = this.shown().map((n) => this.streams.get(n)).filter(Boolean);
    if (!shown.length) return { fps: 0, latency_p50: NaN, latency_p95: NaN };
    return {
      fps: Math.min(...shown.map((s) => s.rate.rate(now))),
      latency_p50: Math.max(...shown.map((s) => s.latency.percentile(50))),
      latency_p95: Math.max(...shown.map((s) => s.latency.percentile(95))),
    };
  }
}
