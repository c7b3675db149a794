// node --test: the haptic cues' rumble (web/js/haptics.js) and the streams each video mode shows
// (web/js/video.js): the parts of those modules that touch no DOM.
import test from 'node:test';
import assert from 'node:assert/strict';
import { rumbleEffect } from '../../web/js/haptics.js';
import { streamsFor } from '../../web/js/video.js';

test('contact rumbles the strong motor, a grasp buzzes the weak one briefly, the slow zone softly', () => {
  assert.deepEqual(rumbleEffect('contact', 0.5, 300), { duration: 300, strongMagnitude: 0.5, weakMagnitude: 0.15 });
  assert.deepEqual(rumbleEffect('grasp', 0.2, 500), { duration: 200, strongMagnitude: 0, weakMagnitude: 0.5 });
  assert.deepEqual(rumbleEffect('slow', 1, 100), { duration: 100, strongMagnitude: 0, weakMagnitude: 0.4 });
});

test('a cue out of range is clamped, a missing one is safe', () => {
  assert.deepEqual(rumbleEffect('contact', 7, 1e6), { duration: 2000, strongMagnitude: 1, weakMagnitude: 0.3 });
  assert.deepEqual(rumbleEffect('contact', NaN, undefined), { duration: 100, strongMagnitude: 0, weakMagnitude: 0 });
});

test('one eye shows one stream, side by side and WebXR both, of the chosen source', () => {
  assert.deepEqual(streamsFor('left', 'headset'), ['headset/left']);
  assert.deepEqual(streamsFor('right', 'camera'), ['stereo/right']);
  assert.deepEqual(streamsFor('stereo', 'headset'), ['headset/left', 'headset/right']);
  assert.deepEqual(streamsFor('xr', 'camera'), ['stereo/left', 'stereo/right']);
});
