// node --test: the map view's transforms and the click-and-drag goal (web/js/map_math.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as m from '../../web/js/map_math.js';

const near = (a, b, tol = 1e-9) => assert.ok(Math.abs(a - b) <= tol, `${a} != ${b}`);

test('map to pixel and back; map y goes up the screen', () => {
  const v = new m.MapView(400, 300);
  v.cx = 5; v.cy = 7; v.scale = 20;
  assert.deepEqual(v.mapToPixel(5, 7), [200, 150]);
  assert.deepEqual(v.mapToPixel(6, 8), [220, 130]);
  const [x, y] = v.pixelToMap(...v.mapToPixel(1.23, -4.5));
  near(x, 1.23); near(y, -4.5);
});

test('fit puts the box inside the canvas, centred', () => {
  const v = new m.MapView(400, 200);
  v.fit(0, 0, 20, 5, 10);
  near(v.scale, Math.min(380 / 20, 180 / 5));
  const [px0, py0] = v.mapToPixel(0, 0), [px1, py1] = v.mapToPixel(20, 5);
  assert.ok(px0 >= 10 && px1 <= 390 && py1 >= 0 && py0 <= 200);
});

test('zoom keeps the point under the pointer', () => {
  const v = new m.MapView(400, 300);
  const before = v.pixelToMap(100, 80);
  v.zoomAt(100, 80, 2.5);
  const after = v.pixelToMap(100, 80);
  near(before[0], after[0]); near(before[1], after[1]);
});

test('grid cells and map points agree, with a rotated origin too', () => {
  const map = { width: 10, height: 5, resolution: 0.1, origin: [-1, 2, 0] };
  assert.deepEqual(m.mapToCell(map, -0.95, 2.05), { col: 0, row: 0 });
  assert.deepEqual(m.mapToCell(map, -0.05, 2.45), { col: 9, row: 4 });
  assert.equal(m.mapToCell(map, 0.01, 2.1), null);
  const rot = { width: 10, height: 5, resolution: 0.1, origin: [0, 0, Math.PI / 2] };
  const [x, y] = m.gridCornerToMap(rot, 10, 0); // 1 m along the grid's x = map +y
  near(x, 0); near(y, 1);
  assert.deepEqual(m.mapToCell(rot, -0.05, 0.95), { col: 9, row: 0 });
  const b = m.mapBounds(rot);
  near(b.x0, -0.5); near(b.x1, 0); near(b.y0, 0); near(b.y1, 1);
});

test('the press is the goal, the drag its heading; a click faces away from the robot', () => {
  const v = new m.MapView(400, 300);
  v.cx = 0; v.cy = 0; v.scale = 50;
  const press = v.mapToPixel(2, 1);
  const up = v.mapToPixel(2, 2); // drag towards map +y
  const g = m.goalFromDrag(v, press, up, { x: 0, y: 0 });
  near(g.x, 2); near(g.y, 1); near(g.yaw, Math.PI / 2);
  const click = m.goalFromDrag(v, press, [press[0] + 3, press[1]], { x: 0, y: 1 });
  near(click.yaw, 0);
  const noRobot = m.goalFromDrag(v, press, press, null);
  near(noRobot.yaw, 0);
});

test('a heading arrow points up the screen for yaw 90°', () => {
  const v = new m.MapView(100, 100);
  const [x0, y0, x1, y1] = m.headingArrow(v, 0, 0, Math.PI / 2, 10);
  near(x1 - x0, 0); near(y1 - y0, -10);
});

test('the grid picture lands where its cells are, for a rotated origin too', () => {
  for (const yaw of [0, 0.7, -2.0]) {
    const map = { width: 8, height: 6, resolution: 0.25, origin: [1.5, -2, yaw] };
    const v = new m.MapView(300, 200);
    v.cx = 1; v.cy = -1; v.scale = 30;
    const [a, b, c, d, e, f] = m.gridImageTransform(v, map);
    for (const [col, row] of [[0, 0], [8, 6], [3, 2]]) {
      // grid corner (col, row) is picture pixel (col, height - row)
      const i = col, j = map.height - row;
      const want = v.mapToPixel(...m.gridCornerToMap(map, col, row));
      near(a * i + c * j + e, want[0], 1e-9);
      near(b * i + d * j + f, want[1], 1e-9);
    }
  }
});
