// node --test: the NTP-style clock offset (web/js/clock.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import { ClockSync, nextSyncDelay } from '../../web/js/clock.js';

test('equal legs give the exact offset', () => {
  const c = new ClockSync();
  // station = page + 100; 10 ms each way.
  assert.ok(c.add(1.0, 101.01, 1.02));
  assert.ok(Math.abs(c.offset - 100) < 1e-9);
  assert.ok(Math.abs(c.rtt - 0.02) < 1e-12);
  assert.ok(Math.abs(c.toStation(2) - 102) < 1e-9);
});

test('the sample with the smallest round trip wins among the last 16', () => {
  const c = new ClockSync(16);
  // A slow sample with an asymmetric leg (offset off by 40 ms), then a fast exact one.
  c.add(0, 100.09, 0.1);
  c.add(1, 101.001, 1.002);
  assert.ok(Math.abs(c.offset - 100) < 1e-9);
  // After 16 more slow samples the fast one has left the window.
  for (let i = 0; i < 16; ++i) c.add(10 + i, 110.09 + i, 10.1 + i);
  assert.equal(c.samples.length, 16);
  assert.ok(Math.abs(c.offset - 100.04) < 1e-9);
});

test('impossible answers are refused', () => {
  const c = new ClockSync();
  assert.equal(c.add(2, 100, 1), false);
  assert.equal(c.add(NaN, 100, 1), false);
  assert.equal(c.synced, false);
  assert.equal(c.offset, 0);
  assert.equal(c.rtt, null);
});

test('four quick samples at start, then every half second', () => {
  assert.deepEqual([0, 1, 2, 3, 4, 20].map(nextSyncDelay), [0.1, 0.1, 0.1, 0.1, 0.5, 0.5]);
});
