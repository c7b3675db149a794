// The map view's geometry: the occupancy grid's cells in `map`, the view's map <-> pixel
// transform, and a goal from a click and drag. No DOM here (unit-tested under node).
//
// Pixels: x right, y down (a canvas). The view looks straight down on `map` with x right and y up
// the screen, so px = W/2 + (x - cx) s and py = H/2 - (y - cy) s, s in pixels per metre, (cx, cy)
// the map point at the canvas's centre.

export class MapView {
  constructor(width, height) {
    this.width = width;
    this.height = height;
    this.cx = 0;
    this.cy = 0;
    this.scale = 40;
  }

  resize(width, height) {
    this.width = width;
    this.height = height;
  }

  mapToPixel(x, y) {
    return [this.width / 2 + (x - this.cx) * this.scale, this.height / 2 - (y - this.cy) * this.scale];
  }

  pixelToMap(px, py) {
    return [this.cx + (px - this.width / 2) / this.scale, this.cy - (py - this.height / 2) / this.scale];
  }

  // Fits the box [x0, x1] x [y0, y1] (m) into the canvas with a margin in pixels.
  fit(x0, y0, x1, y1, margin = 10) {
    const w = Math.max(x1 - x0, 1e-3), h = Math.max(y1 - y0, 1e-3);
    this.scale = Math.max(1e-3, Math.min((this.width - 2 * margin) / w, (this.height - 2 * margin) / h));
    this.cx = (x0 + x1) / 2;
    this.cy = (y0 + y1) / 2;
  }

  // Zooms by `factor` keeping the map point under the pixel (px, py) where it is (the mouse wheel).
  zoomAt(px, py, factor) {
    const [mx, my] = this.pixelToMap(px, py);
    this.scale = Math.min(2000, Math.max(2, this.scale * factor));
    const [nx, ny] = this.pixelToMap(px, py);
    this.cx += mx - nx;
    this.cy += my - ny;
  }

  // Moves the view by a drag of (dx, dy) pixels: the map follows the pointer.
  pan(dx, dy) {
    this.cx -= dx / this.scale;
    this.cy += dy / this.scale;
  }
}

// The map point of a cell's corner (col, row) of a grid (nav_msgs/OccupancyGrid: origin is the
// corner of cell (0, 0), rotated by its yaw).
export function gridCornerToMap(map, col, row) {
  const [ox, oy, yaw] = map.origin;
  const u = col * map.resolution, v = row * map.resolution;
  return [ox + Math.cos(yaw) * u - Math.sin(yaw) * v, oy + Math.sin(yaw) * u + Math.cos(yaw) * v];
}

// The cell {col, row} holding the map point (x, y), or null outside the grid.
export function mapToCell(map, x, y) {
  const [ox, oy, yaw] = map.origin;
  const dx = x - ox, dy = y - oy;
  const u = Math.cos(yaw) * dx + Math.sin(yaw) * dy, v = -Math.sin(yaw) * dx + Math.cos(yaw) * dy;
  const col = Math.floor(u / map.resolution), row = Math.floor(v / map.resolution);
  if (col < 0 || row < 0 || col >= map.width || row >= map.height) return null;
  return { col, row };
}

// The map's bounding box {x0, y0, x1, y1} (its four corners, for a rotated origin too).
export function mapBounds(map) {
  const corners = [
    gridCornerToMap(map, 0, 0), gridCornerToMap(map, map.width, 0),
    gridCornerToMap(map, 0, map.height), gridCornerToMap(map, map.width, map.height),
  ];
  const xs = corners.map((c) => c[0]), ys = corners.map((c) => c[1]);
  return { x0: Math.min(...xs), y0: Math.min(...ys), x1: Math.max(...xs), y1: Math.max(...ys) };
}

// The goal of a click and drag: the press is the position, the drag the heading (from the press
// to the pointer, in map). A drag shorter than `minDragPx` gives no heading: the goal then faces
// away from the robot (the way it will arrive), or 0 without a robot pose.
export function goalFromDrag(view, press, release, robot, minDragPx = 8) {
  const [x, y] = view.pixelToMap(press[0], press[1]);
  const dragged = Math.hypot(release[0] - press[0], release[1] - press[1]) >= minDragPx;
  let yaw;
  if (dragged) {
    const [rx, ry] = view.pixelToMap(release[0], release[1]);
    yaw = Math.atan2(ry - y, rx - x);
  } else if (robot && (robot.x !== x || robot.y !== y)) {
    yaw = Math.atan2(y - robot.y, x - robot.x);
  } else {
    yaw = 0;
  }
  return { x, y, yaw };
}

// A pose's arrow in pixels: tail at the position, head `lengthPx` along the heading (map y is up,
// so the pixel y of the heading is negated).
export function headingArrow(view, x, y, yaw, lengthPx) {
  const [px, py] = view.mapToPixel(x, y);
  return [px, py, px + Math.cos(yaw) * lengthPx, py - Math.sin(yaw) * lengthPx];
}

// The canvas transform (for ctx.setTransform(a, b, c, d, e, f): x' = a i + c j + e,
// y' = b i + d j + f) that draws the grid's picture (mapToRgba: column i, row j from the top) in
// place. Picture pixel (i, j) has its top-left corner at grid corner (i, height - j), which is in
// map o + res R(yaw) (i, height - j); the view then maps (x, y) to (W/2 + (x - cx) s,
// H/2 - (y - cy) s). Composed, with c = cos yaw, n = sin yaw, k = s res:
//   x' = k c i + k n j + W/2 + s (ox - cx) - k n height
//   y' = -k n i + k c j + H/2 - s (oy - cy) - k c height
export function gridImageTransform(view, map) {
  const [ox, oy, yaw] = map.origin;
  const c = Math.cos(yaw), n = Math.sin(yaw), s = view.scale, k = s * map.resolution;
  return [
    k * c, -k * n, k * n, k * c,
    view.width / 2 + s * (ox - view.cx) - k * n * map.height,
    view.height / 2 - s * (oy - view.cy) - k * c * map.height,
  ];
}
