// Browser test 4 (issue 19): a pose goal from the page's form is reached; jogging moves the tool;
// closing the gripper on the simulator's object (gripper_objects in station_sim.yaml: 4 cm in
// `gripper`) shows the grasp on the page. One robot start.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';

let robot, browser, page;
before(async () => {
  robot = await h.startRobot('arm');
  browser = await h.launchBrowser();
  page = await h.openPage(browser, robot);
});
after(async () => {
  await browser?.close();
  await robot?.stop();
});

// Z-Y-X angles of a quaternion {qw, qx, qy, qz}.
function rpy(q) {
  const { qw: w, qx: x, qy: y, qz: z } = q;
  return {
    roll: Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
    pitch: Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x)))),
    yaw: Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)),
  };
}

test('a pose goal from the form is reached by the true arm', async () => {
  const now = robot.probe.latest('sim/arm_joints').tool;
  const angles = rpy(now);
  // The arm starts stretched straight ahead: 30 cm back, 22 cm right, 15 cm up, 0.3 rad of yaw.
  const goal = { x: now.x - 0.3, y: now.y - 0.22, z: now.z + 0.15, roll: angles.roll, pitch: angles.pitch, yaw: angles.yaw + 0.3 };
  for (const [k, v] of Object.entries(goal)) await page.fill(`#arm-form input[name=${k}]`, v.toFixed(4));
  const before = robot.probe.latest('arm/status').goal_id;
  const t0 = h.now();
  await page.click('#arm-form button[type=submit]');
  const moving = await robot.probe.waitFor('arm/status', (m) => m.goal_id > before, 5, 'the goal accepted');
  const done = await robot.probe.waitFor('arm/status', (m) => m.goal_id > before && m.state !== 'moving', 60, 'the goal ended');
  console.log(`arm: goal #${moving.goal_id} ${done.result} after ${(done.t - t0).toFixed(1)} s ${done.reason}`);
  assert.equal(done.result, 'reached', done.reason);
  await h.sleep(0.5);
  const end = robot.probe.latest('sim/arm_joints').tool;
  const off = Math.hypot(end.x - goal.x, end.y - goal.y, end.z - goal.z);
  console.log(`tool at (${end.x.toFixed(3)}, ${end.y.toFixed(3)}, ${end.z.toFixed(3)}), ${(off * 1000).toFixed(1)} mm from the goal`);
  assert.ok(off < 0.005, `${off} m from the goal`);
  await page.waitForFunction(() => /reached/.test(document.querySelector('#arm-result').textContent), null, { timeout: 5000 });
  assert.equal(await page.evaluate(() => document.querySelector('#arm-progress').value), 1);
});

test('jog mode moves the tool to the right while D is held', async () => {
  // Sideways: the shoulder and the elbow (the lift, which up and down would use, accelerates at
  // 0.02 m/s² only: params/arm.yaml).
  const start = robot.probe.latest('sim/arm_joints').tool;
  await page.check('#arm-jog');
  await page.click('h1');
  const t0 = h.now();
  await page.keyboard.down('KeyD');
  await h.sleep(1);
  await page.keyboard.up('KeyD');
  await h.sleep(0.5);
  const end = robot.probe.latest('sim/arm_joints').tool;
  console.log(`jog: tool y ${start.y.toFixed(3)} -> ${end.y.toFixed(3)}, z ${start.z.toFixed(3)} -> ${end.z.toFixed(3)}`);
  assert.ok(start.y - end.y > 0.02, `the tool went ${start.y - end.y} m to the right`);
  assert.ok(Math.abs(end.x - start.x) < 0.01 && Math.abs(end.z - start.z) < 0.01);
  // The base stayed: the keys jogged the arm, not the wheels.
  assert.deepEqual(robot.probe.since('cmd_vel/teleop', t0).filter((m) => m.vy !== 0), []);
  await page.uncheck('#arm-jog');
});

test('closing the gripper on the object shows the grasp', async () => {
  await page.fill('[data-gripper=gripper] input[type=range]', '15');
  await page.click('[data-gripper=gripper] .close');
  const grasp = await robot.probe.waitFor('gripper/state', (m) => m.grasped, 15, 'the grasp');
  console.log(`gripper: ${grasp.state}, ${(grasp.object_width * 1000).toFixed(1)} mm, ${grasp.force.toFixed(1)} N`);
  await page.waitForSelector('[data-gripper=gripper].grasped', { timeout: 5000 });
  const text = await page.textContent('[data-gripper=gripper] .gripper-state');
  const held = text.match(/holding (\d+) mm/);
  assert.ok(held && Math.abs(Number(held[1]) - 40) <= 3, `the page says '${text}'`);
  await page.waitForFunction(() => window.mavi.haptics.last && window.mavi.haptics.last.cue === 'grasp', null, { timeout: 5000 });
  await h.screenshot(page, 'grasp');
  assert.deepEqual(page.problems, []);
});
