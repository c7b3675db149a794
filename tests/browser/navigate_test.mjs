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
  // Facing back down the corridor (a click without a drag would face away from the robot, yaw 0);
  // off the corridor's axis the 0.66 x 0.60 m footprint comes within the navigator's margin of
  // its walls (0.2 rad did at 3.2 m).
  const goal = { x: 2.9, y: 7.25, yaw: Math.PI };
  // Standing still, the lidar's beams fan out along the corridor with unseen cells between them,
  // and the planner plans only through seen space (README, Navigation): drive (W, a second at a
  // time) until the page's map has seen the square around the goal.
  const seen = () => page.evaluate(([gx, gy]) => {
    const m = window.mavi.map.map;
    for (let x = gx - 0.4; x <= gx + 0.4; x += m.resolution)
      for (let y = gy - 0.4; y <= gy + 0.4; y += m.resolution) {
        const u = Math.floor((x - m.origin[0]) / m.resolution), v = Math.floor((y - m.origin[1]) / m.resolution);
        if (u < 0 || v < 0 || u >= m.width || v >= m.height) return false;
        const c = m.cells[v * m.width + u];
        if (c < 0 || c > 50) return false;
      }
    return true;
  }, [goal.x, goal.y]);
  await page.click('h1');
  for (let i = 0; i < 6 && !(await seen()); ++i) {
    await page.keyboard.down('KeyW');
    await h.sleep(1);
    await page.keyboard.up('KeyW');
    await h.sleep(1.5); // the next map (the mapping publishes it every second or so)
  }
  assert.ok(await seen(), 'the map has not seen the goal');
  console.log(`driven to x = ${robot.probe.latest('sim/ground_truth').x.toFixed(2)} before the goal`);
  // Zoom in on the corridor so that a pixel is a couple of centimetres.
  await page.evaluate(() => {
    const v = window.mavi.map.view;
    v.cx = 3; v.cy = 7.25; v.scale = 50;
    window.mavi.map.userMoved = true;
    window.mavi.map.dirty();
  });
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
  assert.ok(Math.abs(Math.atan2(Math.sin(sent.yaw - goal.yaw), Math.cos(sent.yaw - goal.yaw))) < 0.05, 'the drag is the heading');
  await page.waitForFunction(() => window.mavi.nav && /reached|failed|aborted|cancelled/.test(window.mavi.nav.status), null, { timeout: 90000 });
  const status = await page.evaluate(() => window.mavi.nav.status);
  const at = robot.probe.latest('sim/ground_truth');
  const off = Math.hypot(at.x - sent.x, at.y - sent.y);
  console.log(`navigation: '${status}' after ${(h.now() - t0).toFixed(1)} s; truth (${at.x.toFixed(3)}, ${at.y.toFixed(3)}, ${at.yaw.toFixed(2)}), ${off.toFixed(3)} m from the goal`);
  assert.match(status, /reached/);
  assert.ok(off <= 0.15, `${off} m from the goal`);
  await h.screenshot(page, 'goal_reached');
  // The README's picture (docs/station.jpg is one of these): the page after the goal, smaller, as
  // a JPEG.
  await page.setViewportSize({ width: 1200, height: 760 });
  await h.sleep(1);
  await page.screenshot({ path: `${h.ARTIFACTS}/station_readme.jpg`, type: 'jpeg', quality: 70 });
  assert.deepEqual(page.problems, []);
  await page.context().close();
});
