// node --test: the proximity ring's sectors and colours (web/js/proximity_math.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as p from '../../web/js/proximity_math.js';

const near = (a, b, tol = 1e-9) => assert.ok(Math.abs(a - b) <= tol, `${a} != ${b}`);

test('sector 0 is drawn up the screen (forward), sector 3 to the left (base_link +y)', () => {
  const mid = (k) => { const a = p.sectorArc(k); return (a.start + a.end) / 2; };
  const dir = (phi) => [Math.cos(phi), Math.sin(phi)]; // pixels, y down
  const up = dir(mid(0));
  near(up[0], 0); near(up[1], -1);
  const left = dir(mid(3));
  near(left[0], -1); near(left[1], 0);
  const right = dir(mid(9));
  near(right[0], 1); near(right[1], 0);
  for (let k = 0; k < 12; ++k) {
    const a = p.sectorArc(k);
    assert.ok(a.start < a.end);
    near(a.end - a.start, Math.PI / 6);
  }
});

test('near is red, far is green, no reading is grey', () => {
  assert.equal(p.sectorColour(0.02), 'hsl(0, 85%, 45%)');
  assert.equal(p.sectorColour(5), 'hsl(120, 85%, 45%)');
  assert.equal(p.sectorColour((p.NEAR_M + p.FAR_M) / 2), 'hsl(60, 85%, 45%)');
  assert.equal(p.sectorColour(null), 'hsl(0, 0%, 55%)');
  assert.equal(p.sectorColour(NaN), 'hsl(0, 0%, 55%)');
  assert.ok(p.sectorFill(0.1) > p.sectorFill(0.5));
});

test('the monitor state in words', () => {
  assert.equal(p.monitorState('free').level, 'free');
  const s = p.monitorState('stop: 0.04 m from the footprint at (0.4, 0.1)');
  assert.equal(s.level, 'stop');
  assert.match(s.words, /stopped by the collision monitor \(0\.04 m/);
  assert.equal(p.monitorState('slow, approaching: x').level, 'slow');
  assert.equal(p.monitorState(undefined).level, 'unknown');
});
