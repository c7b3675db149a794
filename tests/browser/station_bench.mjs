// The operator station's benchmark (issue 19's targets), on loopback with the simulated robot:
// prints key=value lines. Run by scripts/station_bench.sh (which builds nothing: `make build`
// first).
//   key_to_teleop_ms_p50/p95     a key-down in the page (the event's own time) to the
//                                cmd_vel/teleop message arriving at a DDS reader (target p95 <= 20)
//   capture_to_paint_ms_p50/p95  capture stamp to paint, both eyes side by side at 30 Hz, 640x480 per
//                                eye, measured by the page with its clock offset (target p95 <= 80)
//   paint_fps                    the slower eye's paints per second over the same window
//   station_cpu_core             the station's threads (names matching --threads) while streaming
//                                the stereo pair to one page, in cores (target <= 0.25)
//   client_process_cpu_core      the whole client process (headset view + station + DDS), cores
// Options: --seconds S (the streaming window, 20), --trials N (key presses, 40), --threads REGEX
// (the station's thread names, default "station"), --repeats R (windows, 3; medians printed).
import { readFileSync, readdirSync } from 'node:fs';
import * as h from './harness.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : fallback;
};
const seconds = Number(option('--seconds', '20'));
const trials = Number(option('--trials', '40'));
const repeats = Number(option('--repeats', '3'));
const threadPattern = new RegExp(option('--threads', 'station'));
for (const [k, v] of [['--seconds', seconds], ['--trials', trials], ['--repeats', repeats]]) {
  if (!Number.isInteger(v) || v < 1) {
    console.error(`station_bench: ${k} must be a whole number >= 1`);
    process.exit(2);
  }
}

const percentile = (values, p) => {
  const s = [...values].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.max(0, Math.ceil((p / 100) * s.length) - 1))] : NaN;
};
const median = (values) => percentile(values, 50);
const ms = (s) => (s * 1000).toFixed(1);

// Every process below pid, and their threads: [{pid, tid, comm, ticks}].
function threads(root) {
  const pids = [];
  const walk = (p) => {
    pids.push(p);
    for (const t of safe(() => readdirSync(`/proc/${p}/task`), []))
      for (const c of safe(() => readFileSync(`/proc/${p}/task/${t}/children`, 'utf8'), '').split(/\s+/).filter(Boolean)) walk(Number(c));
  };
  walk(root);
  const out = [];
  for (const pid of pids) {
    const pname = safe(() => readFileSync(`/proc/${pid}/comm`, 'utf8').trim(), '?');
    for (const tid of safe(() => readdirSync(`/proc/${pid}/task`), [])) {
      const stat = safe(() => readFileSync(`/proc/${pid}/task/${tid}/stat`, 'utf8'), null);
      if (!stat) continue;
      // The name is in parentheses and may hold blanks; utime and stime are fields 14 and 15.
      const comm = stat.slice(stat.indexOf('(') + 1, stat.lastIndexOf(')'));
      const rest = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
      out.push({ pid, pname, tid: Number(tid), comm, ticks: Number(rest[11]) + Number(rest[12]) });
    }
  }
  return out;
}
function safe(fn, fallback) {
  try {
    return fn();
  } catch {
    return fallback;
  }
}
const TICKS = 100; // CLK_TCK on Linux

const robot = await h.startRobot('bench', { cameraWidth: 640, cameraHeight: 480, cameraRate: 30, viewRate: 30 });
const browser = await h.launchBrowser();
try {
  const page = await h.openPage(browser, robot, {
    initScript: () => {
      window.__keyTimes = [];
      window.addEventListener('keydown', (e) => window.__keyTimes.push((performance.timeOrigin + e.timeStamp) / 1000), true);
    },
  });

  // 1. Key-down to cmd_vel/teleop: Q and E in turn (a turn in place, undone by the next).
  await page.click('h1');
  const keyLatencies = [];
  for (let i = 0; i < trials; ++i) {
    const key = i % 2 ? 'KeyE' : 'KeyQ';
    const n = await page.evaluate(() => window.__keyTimes.length);
    await page.keyboard.down(key);
    const sign = i % 2 ? -1 : 1;
    const teleop = await robot.probe.waitFor('cmd_vel/teleop', (m) => Math.sign(m.wz) === sign, 2, 'the key on cmd_vel/teleop');
    await page.keyboard.up(key);
    const pressed = await page.evaluate((n) => window.__keyTimes[n], n);
    keyLatencies.push(teleop.t - pressed);
    await h.sleep(0.35);
  }
  console.log(`key_to_teleop_ms_p50=${ms(median(keyLatencies))}`);
  console.log(`key_to_teleop_ms_p95=${ms(percentile(keyLatencies, 95))}`);
  console.log(`key_to_teleop_samples=${keyLatencies.length}`);

  // 2 and 3. Both eyes side by side; capture to paint and the CPU over the same windows.
  await page.selectOption('#video-mode', 'stereo');
  await page.waitForFunction(() => window.mavi.video.stats().fps > 20, null, { timeout: 30000 }).catch(() => {});
  await h.sleep(3);
  const windows = [];
  const findStation = (list) => list.filter((t) => threadPattern.test(t.comm));
  for (let r = 0; r < repeats; ++r) {
    await page.evaluate(() => {
      for (const s of window.mavi.video.streams.values()) {
        s.latency.size = 1e6;
        s.latency.values = [];
      }
    });
    const before = threads(robot.pid);
    const t0 = h.now();
    await h.sleep(seconds);
    const after = threads(robot.pid);
    const span = h.now() - t0;
    const latencies = await page.evaluate(() => ['headset/left', 'headset/right'].flatMap((n) => window.mavi.video.streams.get(n)?.latency.values ?? []));
    const fps = await page.evaluate(() => window.mavi.video.stats().fps);
    const ticks = new Map(before.map((t) => [t.tid, t.ticks]));
    const used = (list) => list.reduce((sum, t) => sum + (t.ticks - (ticks.get(t.tid) ?? t.ticks)), 0) / TICKS / span;
    const station = findStation(after);
    const stationPid = station.length ? station[0].pid : null;
    const client = after.filter((t) => t.pid === stationPid);
    windows.push({
      p50: percentile(latencies, 50), p95: percentile(latencies, 95), n: latencies.length, fps,
      station: used(station), client: used(client), names: [...new Set(station.map((t) => t.comm))],
      perThread: client.map((t) => [t.comm, (t.ticks - (ticks.get(t.tid) ?? t.ticks)) / TICKS / span]).filter(([, c]) => c > 0.005),
    });
  }
  const m = (k) => median(windows.map((w) => w[k]));
  console.log(`capture_to_paint_ms_p50=${ms(m('p50'))}`);
  console.log(`capture_to_paint_ms_p95=${ms(m('p95'))}`);
  console.log(`capture_to_paint_samples=${windows.map((w) => w.n).join(',')}`);
  console.log(`paint_fps=${m('fps').toFixed(1)}`);
  console.log(`station_cpu_core=${m('station').toFixed(3)}`);
  console.log(`station_threads=${windows[0].names.join(',') || 'none matched'}`);
  console.log(`client_process_cpu_core=${m('client').toFixed(3)}`);
  console.log(`windows=${repeats}x${seconds}s p95_ms=${windows.map((w) => ms(w.p95)).join(',')} station_cpu=${windows.map((w) => w.station.toFixed(3)).join(',')}`);
  const busiest = windows[0].perThread.sort((a, b) => b[1] - a[1]).slice(0, 8).map(([n, c]) => `${n}:${c.toFixed(3)}`);
  console.log(`client_threads=${busiest.join(' ')}`);
} finally {
  await browser.close();
  await robot.stop();
}
