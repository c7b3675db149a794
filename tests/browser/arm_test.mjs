// Browser test 4 (issue 19): a pose goal from the page's form is reached; jogging moves the tool
// (keys, and a stand-in gamepad's stick with its trigger as the dead-man); closing the gripper on
// the simulator's object (gripper_objects in station_sim.yaml: 4 cm in `gripper`) shows the grasp
// on the page and rumbles the gamepad. One robot start.
import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';

let robot, browser, page;
before(async () => {
  robot = await h.startRobot('arm');
  browser = await h.launchBrowser();
  page = await h.openPage(browser, robot, { initScript: gamepadStandIn });
});

// A gamepad in the standard mapping whose dual-rumble actuator records what it is asked to play,
// and whose sticks and trigger the test sets (window.__pad): the Gamepad API as the page sees it.
function gamepadStandIn() {
  const buttons = Array.from({ length: 17 }, () => ({ pressed: false, touched: false, value: 0 }));
  window.__rumbles = [];
  window.__pad = {
    id: 'test pad', index: 0, connected: true, mapping: 'standard', timestamp: 0, axes: [0, 0, 0, 0], buttons,
    vibrationActuator: {
      type: 'dual-rumble',
      playEffect(type, params) {
        window.__rumbles.push({ type, ...params });
        return Promise.resolve('complete');
      },
    },
  };
  navigator.getGamepads = () => [window.__pad, null, null, null];
}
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

test('the gamepad jogs the arm only while its right trigger is held', async () => {
  await page.check('#arm-jog');
  const start = robot.probe.latest('sim/arm_joints').tool;
  // Left stick forward, trigger up: nothing.
  await page.evaluate(() => { window.__pad.axes[1] = -1; });
  await h.sleep(0.7);
  const idle = robot.probe.latest('sim/arm_joints').tool;
  assert.ok(Math.hypot(idle.x - start.x, idle.y - start.y) < 0.002, 'moved without the trigger');
  // Trigger held for 1 s: the tool goes forward.
  await page.evaluate(() => { const b = window.__pad.buttons[7]; b.pressed = true; b.value = 1; });
  await h.sleep(1);
  await page.evaluate(() => { const b = window.__pad.buttons[7]; b.pressed = false; b.value = 0; window.__pad.axes[1] = 0; });
  await h.sleep(0.5);
  const end = robot.probe.latest('sim/arm_joints').tool;
  console.log(`gamepad jog: tool x ${start.x.toFixed(3)} -> ${end.x.toFixed(3)}`);
  assert.ok(end.x - start.x > 0.02, `the tool went ${end.x - start.x} m forward`);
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
  // The same cue on the gamepad: a dual rumble of the weak motor.
  const rumble = await page.evaluate(() => window.__rumbles.at(-1));
  console.log(`rumble: ${JSON.stringify(rumble)}`);
  assert.equal(rumble.type, 'dual-rumble');
  assert.ok(rumble.weakMagnitude > 0 && rumble.duration > 0);
  await h.screenshot(page, 'grasp');
  assert.deepEqual(page.problems, []);
});
