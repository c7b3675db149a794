// The page's clock mapped to the station's, in the manner of NTP (PROTOCOL.md, "Clock sync").
// No DOM here (unit-tested under node).
//
// A `time` request leaves at t0 (page clock), the station stamps t1 (its clock), the answer arrives
// at t3 (page clock). If both legs take equally long, the station's t1 happened at the page's
// (t0 + t3) / 2, so offset = t1 - (t0 + t3) / 2 (station minus page), and the error of that offset
// is at most half the round trip rtt = t3 - t0. The sample with the smallest rtt among the last
// `window` is the least uncertain one: its offset is kept.

export class ClockSync {
  constructor(window = 16) {
    this.window = window;
    this.samples = []; // {rtt, offset, at}
  }

  // Adds an answer; returns false (and keeps nothing) for one that cannot be right.
  add(t0, t1, t3) {
    if (![t0, t1, t3].every(Number.isFinite) || t3 < t0) return false;
    this.samples.push({ rtt: t3 - t0, offset: t1 - (t0 + t3) / 2, at: t3 });
    if (this.samples.length > this.window) this.samples.shift();
    return true;
  }

  get synced() {
    return this.samples.length > 0;
  }

  best() {
    let best = null;
    for (const s of this.samples) if (!best || s.rtt < best.rtt) best = s;
    return best;
  }

  // Station minus page, s (0 until the first sample).
  get offset() {
    const b = this.best();
    return b ? b.offset : 0;
  }

  // The newest sample's round trip (what the link does now), s; null before any.
  get rtt() {
    return this.samples.length ? this.samples[this.samples.length - 1].rtt : null;
  }

  // A page time as station time.
  toStation(pageTime) {
    return pageTime + this.offset;
  }
}

// When the next `time` request is due: 4 quickly at start (every 0.1 s), then every 0.5 s.
export function nextSyncDelay(samplesTaken) {
  return samplesTaken < 4 ? 0.1 : 0.5;
}
