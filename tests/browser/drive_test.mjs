// Browser tests 2, 7 and 8 (issue 19): drive and stop (release, and closing the tab), one driver at
// a time, and malformed messages rejected without motion. One robot start; the base starts at
// map (1.0, 7.25), facing +x along the flat's corridor.
import { after, afterEach, before, test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';

let robot, browser;
before(async () => {
  robot = await h.startRobot('drive');
  browser = await h.launchBrowser();
});
afterEach(() => h.closePages());
after(async () => {
  await browser?.close();
  await robot?.stop();
});

const truth = () => robot.probe.latest('sim/ground_truth');

// Waits until the base has been at rest for a moment (after a previous case).
async function atRest() {
  await robot.probe.waitFor('sim/ground_truth', (m) => h.speed(m) < 0.005 && Math.abs(m.wz) < 0.01, 10, 'the base at rest');
  await h.sleep(0.3);
}

// Focus on the page without starting a drag: a click on the header.
const focus = (page) => page.click('h1');

test('malformed messages are answered with an error, move nothing, and the connection stays up', async () => {
  const page = await h.openPage(browser, robot);
  await atRest();
  const start = truth();
  const t0 = h.now();
  const big = JSON.stringify({ type: 'drive', vx: 0.2, vy: 0, wz: 0, pad: 'x'.repeat(70 * 1024) });
  const cases = [
    ['bad JSON', '{"type":"drive","vx":0.2,', null],
    ['not an object', '[1,2,3]', null],
    ['unknown type', '{"type":"fly","vx":1}', 'fly'],
    ['NaN as a string', '{"type":"drive","vx":"NaN","vy":0,"wz":0}', 'drive'],
    ['NaN bare', '{"type":"drive","vx":NaN,"vy":0,"wz":0}', null],
    ['Infinity by overflow', '{"type":"drive","vx":1e999,"vy":0,"wz":0}', null], // not JSON to the station
    ['Infinity as a string', '{"type":"goal","x":"Infinity","y":7,"yaw":0}', 'goal'],
    ['speed out of range', '{"type":"drive","vx":5.0,"vy":0,"wz":0}', 'drive'],
    ['goal out of range', '{"type":"goal","x":5000,"y":7,"yaw":0}', 'goal'],
    ['arm pose out of range', '{"type":"arm_pose","x":3,"y":0,"z":0.5,"roll":0,"pitch":0,"yaw":0}', 'arm_pose'],
    ['gripper force out of range', '{"type":"gripper","gripper":"gripper","action":"close","force":1000}', 'gripper'],
    ['missing field', '{"type":"drive","vx":0.2,"vy":0}', 'drive'],
    ['mistyped field', '{"type":"drive","vx":"fast","vy":0,"wz":0}', 'drive'],
    ['unknown extra field', '{"type":"drive","vx":0.2,"vy":0,"wz":0,"boost":1}', 'drive'],
    ['head not a unit quaternion', '{"type":"head","qw":2,"qx":0,"qy":0,"qz":0,"stamp":0}', 'head'],
    ['over 64 KiB', big, null],
  ];
  for (const [what, text, type] of cases) {
    const before = await page.evaluate(() => window.mavi.errors.length);
    assert.ok(await page.evaluate((t) => window.mavi.socket.sendRaw(t), text), `${what}: the socket is closed`);
    await page.waitForFunction((n) => window.mavi.errors.length > n, before, { timeout: 5000 }).catch(() => {
      throw new Error(`${what}: no error reply`);
    });
    const reply = await page.evaluate(() => window.mavi.errors.at(-1));
    console.log(`${what}: ${JSON.stringify(reply)}`);
    if (type !== null) assert.equal(reply.for, type, what);
    assert.ok(typeof reply.reason === 'string' && reply.reason.length > 0, what);
    assert.ok(await page.evaluate(() => window.mavi.socket.open), `${what}: the connection closed`);
  }
  // Still up: a clock round trip after all of them.
  const samples = await page.evaluate(() => window.mavi.clock.sync.samples.at(-1).at);
  await page.waitForFunction((s) => window.mavi.clock.sync.samples.at(-1).at > s, samples, { timeout: 3000 });
  // Counted in diagnostics.
  await page.waitForFunction((n) => window.mavi.diagnostics?.station?.rejected_messages >= n, cases.length, { timeout: 5000 })
    .catch(async () => {
      throw new Error(`rejected_messages: ${JSON.stringify(await page.evaluate(() => window.mavi.diagnostics?.station))}`);
    });
  await h.sleep(1);
  // Nothing moved: no teleop command but zeros, and the truth where it was.
  const teleop = robot.probe.since('cmd_vel/teleop', t0).filter((m) => m.vx !== 0 || m.vy !== 0 || m.wz !== 0);
  assert.deepEqual(teleop, [], 'a non-zero teleop command');
  const end = truth();
  const moved = Math.hypot(end.x - start.x, end.y - start.y);
  assert.ok(moved < 0.002 && Math.abs(end.yaw - start.yaw) < 0.002, `the base moved ${moved} m`);
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test('holding W for 2 s drives at least 0.3 m forward, and the base stops within 0.3 s of the release', async () => {
  const page = await h.openPage(browser, robot);
  await atRest();
  await focus(page);
  const start = truth();
  await page.keyboard.down('KeyW');
  const down = h.now();
  await h.sleep(2);
  await page.keyboard.up('KeyW');
  const up = h.now();
  await h.sleep(1.5);
  const stopped = h.stoppedAt(robot.probe, up, h.now());
  const end = truth();
  const forward = (end.x - start.x) * Math.cos(start.yaw) + (end.y - start.y) * Math.sin(start.yaw);
  const held = robot.probe.since('sim/ground_truth', down, up);
  const top = Math.max(...held.map(h.speed));
  console.log(`held ${(up - down).toFixed(2)} s: ${forward.toFixed(3)} m forward at up to ${top.toFixed(3)} m/s; ` +
    `at rest ${stopped === null ? 'never' : `${((stopped - up) * 1000).toFixed(0)} ms after the release`}`);
  assert.ok(forward >= 0.3, `${forward} m forward`);
  assert.ok(stopped !== null && stopped - up <= 0.3, `stopped ${stopped - up} s after the release`);
  await page.screenshot({ path: `${h.ARTIFACTS}/driving.png` });
  assert.deepEqual(page.problems, []);
  await page.context().close();
});

test('closing the tab while W is held stops the base within 0.3 s', async () => {
  const page = await h.openPage(browser, robot);
  await atRest();
  await focus(page);
  await page.keyboard.down('KeyW');
  await robot.probe.waitFor('sim/ground_truth', (m) => h.speed(m) > 0.15, 5, 'the base moving');
  await h.sleep(0.5);
  const closing = h.now();
  await page.close();
  await h.sleep(1.5);
  const stopped = h.stoppedAt(robot.probe, closing, h.now());
  console.log(`tab closed: at rest ${stopped === null ? 'never' : `${((stopped - closing) * 1000).toFixed(0)} ms later`}`);
  assert.ok(stopped !== null && stopped - closing <= 0.3, `stopped ${stopped - closing} s after the close`);
  await page.context().close();
});

test('a second page watches until control is handed over to it', async () => {
  const a = await h.openPage(browser, robot);
  const b = await h.openPage(browser, robot, { takeControl: false });
  await atRest();
  const ids = await Promise.all([a, b].map((p) => p.evaluate(() => window.mavi.control.you)));
  await b.waitForFunction((id) => window.mavi.control.driver === id, ids[0], { timeout: 5000 });
  assert.match(await b.textContent('#control-who'), new RegExp(`page ${ids[0]} drives; you watch`));
  assert.ok(await b.evaluate(() => document.body.classList.contains('view-only')));
  assert.ok(await b.isDisabled('#control-take'));
  // The watcher's keys move nothing, and its forged drive is refused by the station.
  const t0 = h.now();
  const start = truth();
  await focus(b);
  await b.keyboard.down('KeyW');
  await h.sleep(1);
  await b.keyboard.up('KeyW');
  const errorsBefore = await b.evaluate(() => window.mavi.errors.length);
  await b.evaluate(() => window.mavi.socket.sendRaw('{"type":"drive","vx":0.2,"vy":0,"wz":0}'));
  await b.waitForFunction((n) => window.mavi.errors.length > n, errorsBefore, { timeout: 5000 });
  const refusal = await b.evaluate(() => window.mavi.errors.at(-1));
  console.log(`the watcher's drive: ${JSON.stringify(refusal)}`);
  assert.equal(refusal.for, 'drive');
  await h.sleep(0.5);
  assert.deepEqual(robot.probe.since('cmd_vel/teleop', t0).filter((m) => m.vx !== 0), []);
  assert.ok(Math.hypot(truth().x - start.x, truth().y - start.y) < 0.002);
  await b.screenshot({ path: `${h.ARTIFACTS}/view_only.png` });
  // Handed over: now b drives and a watches.
  await a.selectOption('#control-hand-to', String(ids[1]));
  await a.click('#control-hand-over');
  await b.waitForFunction(() => window.mavi.control.isDriver, null, { timeout: 5000 });
  await a.waitForFunction(() => !window.mavi.control.isDriver, null, { timeout: 5000 });
  const t1 = h.now();
  await focus(b);
  await b.keyboard.down('KeyW');
  await h.sleep(1);
  await b.keyboard.up('KeyW');
  await h.sleep(1);
  const moved = robot.probe.since('sim/ground_truth', t1).reduce((m, l) => Math.max(m, Math.hypot(l.x - start.x, l.y - start.y)), 0);
  console.log(`after the hand-over b drove ${moved.toFixed(3)} m`);
  assert.ok(moved > 0.1, `b moved the base ${moved} m`);
  assert.deepEqual(a.problems, []);
  assert.deepEqual(b.problems, []);
  await a.context().close();
  await b.context().close();
});
