// What every browser test file shares: starting the simulated robot, its stack and the operator
// station (station_sim.yaml through mavi_bringup), the truth (mavi_station_probe's JSON lines),
// Debian's Chromium through playwright-core, and small helpers to wait on the truth.
//
// Set by ctest (tests/browser/CMakeLists.txt): MAVI_BRINGUP, MAVI_PROBE (the executables),
// MAVI_SOURCE_DIR, MAVI_ARTIFACTS (screenshots and logs, in the build tree), MAVI_DOMAIN (the DDS
// domain: one per test file, so that a file's robot never hears another's).
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, writeFileSync, createWriteStream, rmSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createInterface } from 'node:readline';

// playwright-core from tests/browser/node_modules (scripts/install-deps.sh runs npm ci there).
const { chromium } = await import('playwright-core').catch((e) => {
  throw new Error(`playwright-core is not installed in tests/browser (bash scripts/install-deps.sh): ${e.message}`);
});

const env = (name, fallback) => {
  const v = process.env[name] ?? fallback;
  if (v === undefined) throw new Error(`${name} is not set (the browser tests run from ctest)`);
  return v;
};
export const SOURCE_DIR = env('MAVI_SOURCE_DIR', new URL('../..', import.meta.url).pathname);
export const ARTIFACTS = env('MAVI_ARTIFACTS', join(SOURCE_DIR, 'build', 'station_screenshots'));
mkdirSync(ARTIFACTS, { recursive: true });

// The wall clock, s since the epoch (what the probe stamps its lines with).
export const now = () => (performance.timeOrigin + performance.now()) / 1000;
export const sleep = (s) => new Promise((r) => setTimeout(r, s * 1000));

function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer();
    server.unref();
    server.on('error', reject);
    server.listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}

// The truth: every line of the probe, kept per topic.
class Probe {
  constructor(child) {
    this.child = child;
    this.lines = new Map();
    this.waiters = [];
    createInterface({ input: child.stdout }).on('line', (text) => {
      let m;
      try {
        m = JSON.parse(text);
      } catch {
        return;
      }
      if (!this.lines.has(m.topic)) this.lines.set(m.topic, []);
      const list = this.lines.get(m.topic);
      list.push(m);
      if (list.length > 20000) list.splice(0, 10000);
      this.waiters = this.waiters.filter((w) => !w());
    });
  }

  all(topic) {
    return this.lines.get(topic) ?? [];
  }

  // Lines of a topic that arrived at or after t (and before t1).
  since(topic, t, t1 = Infinity) {
    return this.all(topic).filter((m) => m.t >= t && m.t < t1);
  }

  latest(topic) {
    const list = this.all(topic);
    return list.length ? list[list.length - 1] : null;
  }

  // Waits until predicate(latest line of topic) holds; returns that line.
  waitFor(topic, predicate, timeoutS, what = topic) {
    return new Promise((resolve, reject) => {
      const check = () => {
        const m = this.latest(topic);
        if (m && predicate(m)) {
          clearTimeout(timer);
          resolve(m);
          return true;
        }
        return false;
      };
      const timer = setTimeout(() => {
        this.waiters = this.waiters.filter((w) => w !== check);
        reject(new Error(`timed out after ${timeoutS} s waiting for ${what}; last: ${JSON.stringify(this.latest(topic))}`));
      }, timeoutS * 1000);
      if (!check()) this.waiters.push(check);
    });
  }
}

// The launch (station_sim.yaml with this run's port, token, links and cameras).
function writeLaunch(dir, values) {
  let text = readFileSync(join(SOURCE_DIR, 'tests', 'browser', 'station_sim.yaml'), 'utf8');
  for (const [key, value] of Object.entries(values)) text = text.replaceAll(`@${key}@`, String(value));
  const missing = text.match(/@[A-Z_]+@/);
  if (missing) throw new Error(`station_sim.yaml: ${missing[0]} has no value`);
  const path = join(dir, 'station_sim.yaml');
  writeFileSync(path, text);
  return path;
}

export const TOKEN = 'browser-test-token-0123456789abcdef';

// Starts robot + stack + station and the probe; resolves once the station serves its page, the
// truth flows and the DCM has the arm up. `name` names the logs.
export async function startRobot(name, { cameraWidth = 320, cameraHeight = 240, cameraRate = 30, viewRate = 30 } = {}) {
  const dir = mkdtempSync(join(tmpdir(), `mavi_browser_${name}_`));
  const port = await freePort();
  const domain = env('MAVI_DOMAIN', '0');
  const launch = writeLaunch(dir, {
    DIR: dir, PORT: port, TOKEN, CAMERA_WIDTH: cameraWidth, CAMERA_HEIGHT: cameraHeight,
    CAMERA_RATE: cameraRate, VIEW_WIDTH: cameraWidth, VIEW_HEIGHT: cameraHeight, VIEW_RATE: viewRate,
    WEB_ROOT: join(SOURCE_DIR, 'components', 'station', 'web'), PARAMS: join(SOURCE_DIR, 'params'),
  });
  const logPath = join(ARTIFACTS, `${name}.bringup.log`);
  const log = createWriteStream(logPath);
  // Through a shell that holds the test's pipe on its stdin: when the test ends, or dies (a ctest
  // timeout kills node), the pipe closes and the shell stops the bringup (SIGTERM, then SIGKILL
  // after 15 s), so no real-time robot outlives its test. (Not SIGINT: a non-interactive shell
  // starts its background commands with SIGINT ignored.)
  const guard = 'b="$1"; shift; "$b" "$@" & c=$!; read _; kill -TERM $c 2>/dev/null; ' +
    '( sleep 15; kill -KILL $c 2>/dev/null ) & k=$!; wait $c; s=$?; kill $k 2>/dev/null; exit $s';
  const bringup = spawn('/bin/sh', ['-c', guard, 'guard', env('MAVI_BRINGUP'), launch, '--domain', domain],
    { stdio: ['pipe', 'pipe', 'pipe'] });
  bringup.stdout.pipe(log);
  bringup.stderr.pipe(log);
  const probeChild = spawn(env('MAVI_PROBE'), ['--domain', domain, '--truth-rate', '100'], { stdio: ['pipe', 'pipe', 'pipe'] });
  probeChild.stderr.pipe(createWriteStream(join(ARTIFACTS, `${name}.probe.log`)));
  const probe = new Probe(probeChild);
  let exited = null;
  bringup.on('exit', (code, signal) => {
    exited = { code, signal };
  });
  const robot = {
    dir, port, domain, probe, logPath, pid: bringup.pid,
    base: `http://127.0.0.1:${port}`,
    url: `http://127.0.0.1:${port}/?token=${TOKEN}`,
    async stop() {
      probeChild.stdin.end();
      const gone = (child) => new Promise((r) => (child.exitCode !== null || child.signalCode !== null ? r() : child.on('exit', r)));
      bringup.stdin.end();
      const timer = setTimeout(() => probeChild.kill('SIGTERM'), 5000);
      await Promise.all([gone(bringup), gone(probeChild)]);
      clearTimeout(timer);
      rmSync(dir, { recursive: true, force: true });
    },
  };
  try {
    const until = now() + 60;
    for (;;) {
      if (exited) throw new Error(`mavi_bringup exited (${JSON.stringify(exited)}); see ${logPath}`);
      try {
        const r = await fetch(robot.base + '/');
        if (r.ok) break;
      } catch {}
      if (now() > until) throw new Error(`the station did not serve ${robot.base} within 60 s; see ${logPath}`);
      await sleep(0.2);
    }
    await probe.waitFor('sim/ground_truth', () => true, 60, 'the ground truth');
    await probe.waitFor('arm/status', () => true, 60, 'the arm');
    await probe.waitFor('sim/arm_joints', () => true, 30, 'the arm joints');
  } catch (e) {
    await robot.stop();
    throw e;
  }
  return robot;
}

export async function launchBrowser() {
  return chromium.launch({
    executablePath: process.env.MAVI_CHROMIUM ?? '/usr/bin/chromium',
    // Running as root (CI) needs --no-sandbox; no throttling of a page the headless browser thinks
    // is hidden. Not --use-angle=swiftshader: compositing through it paints 13 fps here where the
    // default paints 30 (and WebGL2, for the XR eye views, is there either way).
    // --enable-unsafe-swiftshader: WebGL on the CPU (no GPU here), which Chromium no longer falls
    // back to by itself.
    args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--disable-background-timer-throttling', '--disable-renderer-backgrounding',
      '--disable-backgrounding-occluded-windows'],
  });
}

// The browser contexts the tests opened, closed after each test whatever its outcome (a page
// left open would keep driving).
const contexts = new Set();
export async function closePages() {
  await Promise.all([...contexts].map((c) => c.close().catch(() => {})));
  contexts.clear();
}

// Opens the page and waits for it to be connected (and, with takeControl, to drive). Console
// errors and page errors are collected in page.problems.
export async function openPage(browser, robot, { takeControl = true, initScript = null, url = robot.url } = {}) {
  const context = await browser.newContext({ viewport: { width: 1440, height: 900 } });
  contexts.add(context);
  context.on('close', () => contexts.delete(context));
  const page = await context.newPage();
  page.problems = [];
  page.on('console', (m) => {
    if (m.type() === 'error') page.problems.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => page.problems.push(`page error: ${e.message}`));
  if (initScript) await page.addInitScript(initScript);
  await page.goto(url);
  await page.waitForFunction(() => window.mavi && window.mavi.socket.open && window.mavi.clock.sync.synced, null, { timeout: 20000 });
  if (takeControl) {
    await page.waitForFunction(() => window.mavi.control.you !== null, null, { timeout: 10000 });
    if (!(await page.evaluate(() => window.mavi.control.isDriver))) {
      await page.click('#control-take');
      await page.waitForFunction(() => window.mavi.control.isDriver, null, { timeout: 10000 });
    }
  }
  return page;
}

export async function screenshot(page, name) {
  const path = join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path });
  return path;
}

// The truth's planar speed of a ground-truth line, m/s.
export const speed = (m) => Math.hypot(m.vx, m.vy);

// The first time after t0 from which the base stays at rest (speed below `rest` and yaw rate below
// `restW` in every later sample up to t1); null if it never settles.
export function stoppedAt(probe, t0, t1, rest = 0.01, restW = 0.02) {
  const lines = probe.since('sim/ground_truth', t0, t1);
  let at = null;
  for (const m of lines) {
    const still = speed(m) < rest && Math.abs(m.wz) < restW;
    if (still && at === null) at = m.t;
    if (!still) at = null;
  }
  return at;
}
