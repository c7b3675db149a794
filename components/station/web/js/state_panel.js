// The state panel: each device's state, temperature and voltage (from `diagnostics`), the link's
// round trip, the video's rate and latency, the battery, and the station's own counters.
const LEVELS = ['ok', 'warn', 'error', 'stale'];

// The value of the first key that contains one of `words` (diagnostics key names vary by device).
function pick(values, words) {
  for (const [k, v] of Object.entries(values ?? {})) {
    const key = k.toLowerCase();
    if (words.some((w) => key.includes(w))) return v;
  }
  return '';
}

export class StatePanel {
  constructor(root, socket, clock, video) {
    this.root = root;
    this.clock = clock;
    this.video = video;
    this.diagnostics = null;
    this.ptru = null;
    const $ = (sel) => root.querySelector(sel);
    this.el = {
      rtt: $('#state-rtt'), fps: $('#state-fps'), latency: $('#state-latency'), battery: $('#state-battery'),
      rejected: $('#state-rejected'), devices: $('#state-devices'), head: $('#state-head'),
      downlink: $('#state-downlink'),
    };
    socket.on('diagnostics', (m) => {
      this.diagnostics = m;
      this.showDevices(m);
    });
    socket.on('ptru', (m) => {
      this.ptru = m;
    });
    setInterval(() => this.showLink(), 500);
  }

  showLink() {
    const rtt = this.clock.sync.rtt;
    this.el.rtt.textContent = rtt === null ? '—' : `${(rtt * 1000).toFixed(1)} ms`;
    const v = this.video.stats();
    this.el.fps.textContent = `${v.fps.toFixed(1)} fps`;
    this.el.latency.textContent = Number.isFinite(v.latency_p50)
      ? `${(v.latency_p50 * 1000).toFixed(0)} ms (p95 ${(v.latency_p95 * 1000).toFixed(0)})`
      : '—';
    if (this.ptru) {
      const deg = (r) => ((r * 180) / Math.PI).toFixed(1);
      this.el.head.textContent = `pan ${deg(this.ptru.pan)}° tilt ${deg(this.ptru.tilt)}° roll ${deg(this.ptru.roll)}°, off by ${deg(this.ptru.view_error)}°`;
      this.el.downlink.textContent = `${(this.ptru.downlink_latency * 1000).toFixed(0)} ms`;
    }
  }

  showDevices(m) {
    this.el.battery.textContent = Number.isFinite(m.battery_v) ? `${m.battery_v.toFixed(2)} V` : '—';
    this.el.rejected.textContent = `${m.station.rejected_messages} rejected · ${m.station.clients} page(s)`;
    const rows = m.devices.map((d) => {
      const tr = document.createElement('tr');
      tr.dataset.level = LEVELS[d.level] ?? 'stale';
      const cells = [d.name, LEVELS[d.level] ?? String(d.level), pick(d.values, ['temperature', 'temp']),
        pick(d.values, ['voltage', 'volt']), d.message];
      for (const text of cells) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.append(td);
      }
      return tr;
    });
    this.el.devices.replaceChildren(...rows);
  }
}
