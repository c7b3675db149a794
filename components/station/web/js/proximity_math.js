// The proximity ring's pure parts: where each of the 12 sectors is drawn and its colour. No DOM
// here (unit-tested under node).
//
// Sector k (PROTOCOL.md) is centred on the direction θk = k · 30° in base_link, counter-clockwise
// from +x. The ring is drawn with the robot's forward up the screen and its left to the left: a
// base_link direction (cos θ, sin θ) is the screen direction (-sin θ, -cos θ) (pixels, y down),
// whose canvas angle (clockwise from the screen's +x) is φ = -π/2 - θ.

export const SECTORS = 12;
export const SECTOR_WIDTH = (2 * Math.PI) / SECTORS;

export function canvasAngle(theta) {
  return -Math.PI / 2 - theta;
}

// The canvas arc of sector k: {start, end} with start < end, for ctx.arc(..., start, end).
export function sectorArc(k) {
  const theta = k * SECTOR_WIDTH;
  return { start: canvasAngle(theta + SECTOR_WIDTH / 2), end: canvasAngle(theta - SECTOR_WIDTH / 2) };
}

// Colour by distance (from the robot's footprint, as the station measures it): red at or below
// `near` (m; the collision monitor stops 0.05 m short), through orange (it slows within 0.15 m)
// and yellow, green at or beyond `far`; grey for no reading (null: nothing seen in that sector).
// Hue runs 0 (red) -> 120 (green) linearly in distance between near and far.
export const NEAR_M = 0.05;
export const FAR_M = 0.6;
export function sectorColour(distance, near = NEAR_M, far = FAR_M) {
  if (distance === null || distance === undefined || !Number.isFinite(distance)) return 'hsl(0, 0%, 55%)';
  const t = Math.max(0, Math.min(1, (distance - near) / (far - near)));
  return `hsl(${Math.round(120 * t)}, 85%, 45%)`;
}

// How full the sector is drawn (the nearer, the fuller): 1 at `near`, 0.25 at `far` and beyond.
export function sectorFill(distance, near = NEAR_M, far = FAR_M) {
  if (distance === null || distance === undefined || !Number.isFinite(distance)) return 0.25;
  const t = Math.max(0, Math.min(1, (distance - near) / (far - near)));
  return 1 - 0.75 * t;
}

// The collision monitor's state text in the operator's words: {level: 'free'|'slow'|'stop',
// words}. The monitor says "free", or "slow: ..." / "stop: ..." with the reason.
export function monitorState(text) {
  if (typeof text !== 'string' || text === '') return { level: 'unknown', words: 'no word from the collision monitor' };
  if (text === 'free') return { level: 'free', words: 'free: nothing near' };
  if (text.startsWith('stop')) return { level: 'stop', words: `stopped by the collision monitor (${text.replace(/^stop:?\s*/, '')})` };
  if (text.startsWith('slow')) return { level: 'slow', words: `slowed by the collision monitor (${text.replace(/^slow:?\s*,?\s*/, '')})` };
  return { level: 'unknown', words: text };
}
