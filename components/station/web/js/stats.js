// Rates and percentiles for the state panel and the benchmark. No DOM here (unit-tested under
// node).

// Events per second over the last `windowS` seconds.
export class RateMeter {
  constructor(windowS = 2) {
    this.windowS = windowS;
    this.times = [];
  }
  add(t) {
    this.times.push(t);
    while (this.times.length && this.times[0] < t - this.windowS) this.times.shift();
  }
  rate(now) {
    while (this.times.length && this.times[0] < now - this.windowS) this.times.shift();
    if (this.times.length < 2) return 0;
    const span = this.times[this.times.length - 1] - this.times[0];
    return span > 0 ? (this.times.length - 1) / span : 0;
  }
}

// The p-th percentile (0-100) of `values`, nearest rank; NaN when empty.
export function percentile(values, p) {
  if (!values.length) return NaN;
  const sorted = [...values].sort((a, b) => a - b);
  const rank = Math.ceil((p / 100) * sorted.length);
  return sorted[Math.min(sorted.length - 1, Math.max(0, rank - 1))];
}

// The last `size` values, for a latency's median or p95.
export class Window {
  constructor(size = 120) {
    this.size = size;
    this.values = [];
  }
  add(v) {
    this.values.push(v);
    if (this.values.length > this.size) this.values.shift();
  }
  percentile(p) {
    return percentile(this.values, p);
  }
}
