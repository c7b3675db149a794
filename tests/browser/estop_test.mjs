// Browser test 6 (issue 19): the emergency stop (Space, or the button on any page) stops the base
// and the arm within 0.2 s; they stay stopped until the driver releases it.
import { after, afterEach, before, test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';

let robot, browser;
before(async () => {
  robot = await h.startRobot('estop');
  browser = await h.launchBrowser();
});
afterEach(() => h.closePages());
after(async () => {
  await browser?.close();
  await robot?.stop();
});

// The first time after t0 from which the arm's tool point moves slower than `rest` m/s (over each
// 50 ms of the truth) up to t1: the arm stopped as the base is, by speed. The joints themselves
// settle later: the lift ramps down at 0.02 m/s² (params/arm.yaml), a few millimetres after the
// tool has come to rest; armSettledAt is that time, printed beside it.
function armStoppedAt(probe, t0, t1, rest = 0.01) {
  const lines = probe.since('sim/arm_joints', t0 - 0.05, t1);
  let at = null;
  for (let i = 0, j = 0; i < lines.length; ++i) {
    while (lines[i].t - lines[j].t > 0.05) ++j;
    if (lines[i].t < t0 || lines[i].t - lines[j].t < 0.04) continue;
    const a = lines[j].tool, b = lines[i].tool, dt = lines[i].t - lines[j].t;
    const still = Math.hypot(b.x - a.x, b.y - a.y, b.z - a.z) / dt < rest;
    if (still && at === null) at = lines[i].t;
    if (!still) at = null;
  }
  return at;
}

// The first time after t0 from which every joint stays within `tol` (rad or m) of where it is.
function armSettledAt(probe, t0, t1, tol = 0.002) {
  const lines = probe.since('sim/arm_joints', t0, t1);
  for (let i = 0; i < lines.length; ++i) {
    const q = lines[i].q;
    if (lines.slice(i).every((l) => l.q.every((v, j) => Math.abs(v - q[j]) < tol))) return lines[i].t;
  }
  return null;
}

test('Space stops the base and the arm within 0.2 s, and they stay stopped until released', async () => {
  const page = await h.openPage(browser, robot);
  const tool = robot.probe.latest('sim/arm_joints').tool;
  // A long arm move (40 cm up) and the base driving, then the stop.
  await page.fill('#arm-form input[name=x]', String(tool.x - 0.2));
  await page.fill('#arm-form input[name=y]', String(tool.y));
  await page.fill('#arm-form input[name=z]', String(tool.z + 0.4));
  await page.click('#arm-form button[type=submit]');
  await robot.probe.waitFor('arm/status', (m) => m.state === 'moving', 5, 'the arm moving');
  await page.click('h1');
  await page.keyboard.down('KeyW');
  await robot.probe.waitFor('sim/ground_truth', (m) => h.speed(m) > 0.15, 5, 'the base moving');
  await page.keyboard.press('Space');
  const t = h.now();
  await robot.probe.waitFor('estop', (m) => m.engaged, 2, 'estop engaged on DDS');
  await h.sleep(1.5);
  const base = h.stoppedAt(robot.probe, t, h.now());
  const arm = armStoppedAt(robot.probe, t, h.now());
  const settled = armSettledAt(robot.probe, t, h.now());
  const after = (x) => (x === null ? 'never' : `${((x - t) * 1000).toFixed(0)} ms`);
  const q0 = robot.probe.since('sim/arm_joints', t - 0.1, t).at(-1).q;
  const q1 = robot.probe.latest('sim/arm_joints').q;
  console.log(`estop: base at rest ${after(base)}, tool at rest ${after(arm)}, joints settled (2 mrad / 2 mm) ` +
    `${after(settled)} after Space; joints moved ${q1.map((v, j) => (v - q0[j]).toFixed(4)).join(' ')} from the stop`);
  assert.ok(base !== null && base - t <= 0.2, `base stopped after ${base - t} s`);
  assert.ok(arm !== null && arm - t <= 0.2, `arm stopped after ${arm - t} s`);
  await page.waitForSelector('#estop-banner:not([hidden])');
  await h.screenshot(page, 'estop');
  // W is still held: nothing moves for 2 s; a new arm goal moves nothing either.
  await page.click('#arm-form button[type=submit]');
  const held = h.now();
  await h.sleep(2);
  assert.ok(robot.probe.since('sim/ground_truth', held).every((m) => h.speed(m) < 0.01), 'the base moved while stopped');
  assert.ok(armSettledAt(robot.probe, held, h.now()) === robot.probe.since('sim/arm_joints', held)[0].t, 'the arm moved while stopped');
  await page.keyboard.up('KeyW');
  // A watching page may stop too, but not release.
  const watcher = await h.openPage(browser, robot, { takeControl: false });
  assert.ok(await watcher.isDisabled('#estop-release'));
  // The driver releases: the base drives again.
  await page.click('#estop-release');
  await robot.probe.waitFor('estop', (m) => !m.engaged, 2, 'estop released on DDS');
  await page.waitForSelector('#estop-banner', { state: 'hidden' });
  await page.click('h1');
  await page.keyboard.down('KeyW');
  await robot.probe.waitFor('sim/ground_truth', (m) => h.speed(m) > 0.1, 5, 'the base driving after the release');
  await page.keyboard.up('KeyW');
  // The watcher's button stops it again.
  await watcher.click('#estop');
  await robot.probe.waitFor('estop', (m) => m.engaged, 2, "the watcher's stop on DDS");
  assert.deepEqual(page.problems, []);
  assert.deepEqual(watcher.problems, []);
});
