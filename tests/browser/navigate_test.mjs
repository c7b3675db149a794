// Browser test 3 (issue 19): a click-and-drag goal on the page's map is reached, within 0.15 m of
// the truth. The base starts at map (1.0, 7.25) facing +x in the flat's corridor (y 6.5-8.0,
// x 0-12: params/worlds/flat.yaml), which the lidar sees from the start.
import { after, afterEach, before, test } from 'node:test';
import assert from 'node:assert/strict';
import * as h from './harness.mjs';

let robot, browser;
before(async () => {
  robot = await h.startRobot('navigate');
  browser = await h.launchBrowser();
});
afterEach(() => h.closePages());
after(async () => {
  await browser?.close();
  await robot?.stop();
});

// The page's map canvas pixel of a map point, as client (CSS) coordinates for the mouse.
async function clientPoint(page, x, y) {
  return page.evaluate(([x, y]) => {
    const panel = window.mavi.map;
    const [px, py] = panel.view.mapToPixel(x, y);
    const r = panel.canvas.getBoundingClientRect();
    return [r.left + (px * r.width) / panel.canvas.width, r.top + (py * r.height) / panel.canvas.height];
  }, [x, y]);
}

test('a goal pressed and dragged on the map is reached within 0.15 m of the truth', async () => {
  const page = await h.openPage(browser, robot);
  await page.waitForFunction(() => window.mavi.map.map !== null && window.mavi.map.pose !== null, null, { timeout: 30000 });
  // Standing still, the lidar's beams fan out along the corridor with unseen cells between them,
  // and the planner plans only through seen space (README, Navigation): drive a little first.
  await page.click('h1');
  await page.keyboard.down('KeyW');
  await h.sleep(2);
  await page.keyboard.up('KeyW');
  await h.sleep(1.5);
  // Zoom in on the corridor so that a pixel is a couple of centimetres.
  await page.evaluate(() => {
    const v = window.mavi.map.view;
    v.cx = 3; v.cy = 7.25; v.scale = 50;
    window.mavi.map.userMoved = true;
    window.mavi.map.dirty();
  });
  // The heading a little off the corridor's axis (0.66 x 0.60 m footprint, 1.5 m corridor: 0.5 rad would
  // touch its walls).
  const goal = { x: 3.5, y: 7.25, yaw: 0.2 };
  const [px, py] = await clientPoint(page, goal.x, goal.y);
  const [dx, dy] = await clientPoint(page, goal.x + Math.cos(goal.yaw), goal.y + Math.sin(goal.yaw));
  await page.mouse.move(px, py);
  await page.mouse.down();
  await page.mouse.move(dx, dy, { steps: 10 });
  await h.screenshot(page, 'goal_drag');
  await page.mouse.up();
  const t0 = h.now();
  // The station echoes the goal it published on goal_pose.
  await page.waitForFunction(() => window.mavi.map.goal !== null, null, { timeout: 5000 });
  const sent = await page.evaluate(() => window.mavi.map.goal);
  console.log(`goal from the drag: ${JSON.stringify(sent)}`);
  assert.ok(Math.hypot(sent.x - goal.x, sent.y - goal.y) < 0.05, 'the press is the position');
  assert.ok(Math.abs(sent.yaw - goal.yaw) < 0.05, 'the drag is the heading');
  await page.waitForFunction(() => window.mavi.nav && /reached|failed|aborted|cancelled/.test(window.mavi.nav.status), null, { timeout: 90000 });
  const status = await page.evaluate(() => window.mavi.nav.status);
  const at = robot.probe.latest('sim/ground_truth');
  const off = Math.hypot(at.x - sent.x, at.y - sent.y);
  console.log(`navigation: '${status}' after ${(h.now() - t0).toFixed(1)} s; truth (${at.x.toFixed(3)}, ${at.y.toFixed(3)}, ${at.yaw.toFixed(2)}), ${off.toFixed(3)} m from the goal`);
  assert.match(status, /reached/);
  assert.ok(off <= 0.15, `${off} m from the goal`);
  await h.screenshot(page, 'goal_reached');
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
