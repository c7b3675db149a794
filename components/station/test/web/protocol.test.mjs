// node --test: binary frames and the map's pixels (web/js/protocol.js), and the rates (stats.js).
import test from 'node:test';
import assert from 'node:assert/strict';
import * as pr from '../../web/js/protocol.js';
import { RateMeter, percentile, Window } from '../../web/js/stats.js';

test('a binary frame round-trips, and its payload is a view', () => {
  const payload = new Uint8Array([0xff, 0xd8, 1, 2, 3]);
  const frame = pr.makeBinaryFrame(pr.FRAME_VIDEO, { stream: 'headset/left', stamp: 1.5, seq: 3 }, payload);
  assert.deepEqual([...frame.subarray(0, 4)], [1, 0, 0, 0]);
  const f = pr.parseBinaryFrame(frame.buffer);
  assert.equal(f.kind, 1);
  assert.deepEqual(f.meta, { stream: 'headset/left', stamp: 1.5, seq: 3 });
  assert.deepEqual([...f.payload], [...payload]);
  assert.equal(f.payload.buffer, frame.buffer);
});

test('malformed frames are refused with a reason', () => {
  assert.throws(() => pr.parseBinaryFrame(new Uint8Array(5)), /5 bytes/);
  const f = pr.makeBinaryFrame(2, { a: 1 }, new Uint8Array(0));
  new DataView(f.buffer).setUint32(4, 999, true);
  assert.throws(() => pr.parseBinaryFrame(f), /meta of 999/);
  assert.throws(() => pr.parseBinaryFrame(pr.makeBinaryFrame(1, [1], new Uint8Array(0))), /not an object/);
});

test('a map is checked against its cells and drawn top row first', () => {
  const cells = new Uint8Array([0, 100, 255 /* -1 */, 50, 0, 0]);
  const meta = { width: 3, height: 2, resolution: 0.05, origin: [0, 0, 0], stamp: 1 };
  const map = pr.decodeMap(meta, cells);
  assert.equal(map.cells[2], -1);
  assert.throws(() => pr.decodeMap({ ...meta, width: 4 }, cells), /6 cells for 4 x 2/);
  assert.throws(() => pr.decodeMap({ ...meta, origin: [0, 0] }, cells), /origin/);
  const rgba = pr.mapToRgba(map, new Uint8ClampedArray(24));
  // picture row 0 = grid row 1: [50, 0, 0]
  assert.equal(rgba[0], Math.round(255 - 127.5));
  assert.equal(rgba[4], 255);
  // picture row 1 = grid row 0: [0, 100, -1]
  assert.equal(rgba[12], 255);
  assert.equal(rgba[16], 0);
  assert.deepEqual([...rgba.subarray(20, 24)], [160, 160, 170, 255]);
});

test('rate over a window and nearest-rank percentiles', () => {
  const r = new RateMeter(2);
  for (let i = 0; i <= 90; ++i) r.add(i / 30);
  assert.ok(Math.abs(r.rate(3) - 30) < 1e-6);
  assert.equal(r.rate(100), 0);
  assert.equal(percentile([5, 1, 4, 2, 3], 50), 3);
  assert.equal(percentile(Array.from({ length: 100 }, (_, i) => i + 1), 95), 95);
  assert.ok(Number.isNaN(percentile([], 50)));
  const w = new Window(3);
  [9, 1, 2, 3].forEach((v) => w.add(v));
  assert.equal(w.percentile(100), 3);
});
