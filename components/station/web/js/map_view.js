// The map (the `map` binary frame), the robot's pose, the scan points, the plan and the goal on a
// canvas. Press and drag sets a goal: the press is the position, the drag the heading. The wheel
// zooms; a right or middle drag pans; "fit" shows the whole map.
import { FRAME_MAP, decodeMap, mapToRgba } from './protocol.js';
import { MapView, goalFromDrag, gridImageTransform, headingArrow, mapBounds } from './map_math.js';

export class MapPanel {
  // onGoal({x, y, yaw}) sends a goal.
  constructor(canvas, socket, onGoal) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.view = new MapView(canvas.width, canvas.height);
    this.onGoal = onGoal;
    this.map = null;
    this.picture = null; // an offscreen canvas of the grid
    this.pose = null;
    this.scan = [];
    this.plan = [];
    this.goal = null;
    this.drag = null; // {press, now} while a goal is being set
    this.pan = null;
    this.userMoved = false;
    socket.onBinary(FRAME_MAP, (frame) => this.setMap(frame));
    socket.on('pose', (m) => { this.pose = m; this.dirty(); });
    socket.on('scan', (m) => { this.scan = m.points; this.dirty(); });
    socket.on('plan', (m) => { this.plan = m.points; this.dirty(); });
    socket.on('goal', (m) => { this.goal = m.x === undefined || m.x === null ? null : m; this.dirty(); });
    this.setupPointer();
    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  resize() {
    const r = this.canvas.getBoundingClientRect();
    const w = Math.max(100, Math.round(r.width)), h = Math.max(100, Math.round(r.height));
    if (w === this.canvas.width && h === this.canvas.height) return;
    this.canvas.width = w;
    this.canvas.height = h;
    this.view.resize(w, h);
    if (!this.userMoved) this.fit();
    this.dirty();
  }

  setMap(frame) {
    let map;
    try {
      map = decodeMap(frame.meta, frame.payload);
    } catch (e) {
      console.warn('map:', e.message);
      return;
    }
    const grew = !this.map || map.width !== this.map.width || map.height !== this.map.height;
    this.map = map;
    const picture = document.createElement('canvas');
    picture.width = map.width;
    picture.height = map.height;
    const pctx = picture.getContext('2d');
    const image = pctx.createImageData(map.width, map.height);
    mapToRgba(map, image.data);
    pctx.putImageData(image, 0, 0);
    this.picture = picture;
    if (grew && !this.userMoved) this.fit();
    this.dirty();
  }

  fit() {
    if (!this.map) return;
    const b = mapBounds(this.map);
    this.view.fit(b.x0, b.y0, b.x1, b.y1, 8);
    this.userMoved = false;
    this.dirty();
  }

  // The pointer's position on the canvas, in canvas pixels.
  at(e) {
    const r = this.canvas.getBoundingClientRect();
    return [((e.clientX - r.left) * this.canvas.width) / r.width, ((e.clientY - r.top) * this.canvas.height) / r.height];
  }

  setupPointer() {
    const c = this.canvas;
    c.addEventListener('contextmenu', (e) => e.preventDefault());
    c.addEventListener('pointerdown', (e) => {
      c.setPointerCapture(e.pointerId);
      const p = this.at(e);
      if (e.button === 0 && this.map) this.drag = { press: p, now: p };
      else if (e.button === 1 || e.button === 2) this.pan = p;
      e.preventDefault();
    });
    c.addEventListener('pointermove', (e) => {
      const p = this.at(e);
      if (this.drag) {
        this.drag.now = p;
        this.dirty();
      } else if (this.pan) {
        this.view.pan(p[0] - this.pan[0], p[1] - this.pan[1]);
        this.pan = p;
        this.userMoved = true;
        this.dirty();
      }
    });
    c.addEventListener('pointerup', (e) => {
      if (this.drag) {
        const goal = goalFromDrag(this.view, this.drag.press, this.at(e), this.pose);
        this.drag = null;
        this.onGoal(goal);
        this.dirty();
      }
      this.pan = null;
    });
    c.addEventListener('pointercancel', () => {
      this.drag = null;
      this.pan = null;
      this.dirty();
    });
    c.addEventListener('wheel', (e) => {
      e.preventDefault();
      const p = this.at(e);
      this.view.zoomAt(p[0], p[1], e.deltaY < 0 ? 1.2 : 1 / 1.2);
      this.userMoved = true;
      this.dirty();
    }, { passive: false });
  }

  dirty() {
    if (this.frameRequested) return;
    this.frameRequested = true;
    requestAnimationFrame(() => {
      this.frameRequested = false;
      this.draw();
    });
  }

  arrow(x, y, yaw, length, colour) {
    const ctx = this.ctx;
    const [x0, y0, x1, y1] = headingArrow(this.view, x, y, yaw, length);
    const a = Math.atan2(y1 - y0, x1 - x0);
    ctx.strokeStyle = colour;
    ctx.fillStyle = colour;
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    ctx.moveTo(x0, y0);
    ctx.lineTo(x1, y1);
    ctx.stroke();
    ctx.beginPath();
    ctx.moveTo(x1, y1);
    ctx.lineTo(x1 - 8 * Math.cos(a - 0.45), y1 - 8 * Math.sin(a - 0.45));
    ctx.lineTo(x1 - 8 * Math.cos(a + 0.45), y1 - 8 * Math.sin(a + 0.45));
    ctx.closePath();
    ctx.fill();
    ctx.beginPath();
    ctx.arc(x0, y0, 4, 0, 2 * Math.PI);
    ctx.fill();
  }

  draw() {
    const { ctx, view } = this;
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.fillStyle = '#8a8a92';
    ctx.fillRect(0, 0, this.canvas.width, this.canvas.height);
    if (this.picture) {
      ctx.imageSmoothingEnabled = false;
      ctx.setTransform(...gridImageTransform(view, this.map));
      ctx.drawImage(this.picture, 0, 0);
      ctx.setTransform(1, 0, 0, 1, 0, 0);
    } else {
      ctx.fillStyle = '#222';
      ctx.font = '14px sans-serif';
      ctx.fillText('waiting for the map…', 12, 24);
    }
    if (this.plan.length >= 4) {
      ctx.strokeStyle = '#1f77d0';
      ctx.lineWidth = 2;
      ctx.beginPath();
      for (let i = 0; i + 1 < this.plan.length; i += 2) {
        const [px, py] = view.mapToPixel(this.plan[i], this.plan[i + 1]);
        if (i === 0) ctx.moveTo(px, py);
        else ctx.lineTo(px, py);
      }
      ctx.stroke();
    }
    ctx.fillStyle = '#e0206a';
    for (let i = 0; i + 1 < this.scan.length; i += 2) {
      const [px, py] = view.mapToPixel(this.scan[i], this.scan[i + 1]);
      ctx.fillRect(px - 1, py - 1, 2.5, 2.5);
    }
    if (this.goal) this.arrow(this.goal.x, this.goal.y, this.goal.yaw, 22, '#1b9e3e');
    if (this.drag) {
      const g = goalFromDrag(view, this.drag.press, this.drag.now, this.pose);
      this.arrow(g.x, g.y, g.yaw, 22, '#f0a020');
    }
    if (this.pose) {
      const [px, py] = view.mapToPixel(this.pose.x, this.pose.y);
      // The robot's footprint, about 0.5 m square, with its heading.
      const half = Math.max(4, 0.25 * view.scale);
      ctx.save();
      ctx.translate(px, py);
      ctx.rotate(-this.pose.yaw);
      ctx.fillStyle = 'rgba(255, 140, 0, 0.55)';
      ctx.strokeStyle = '#b35c00';
      ctx.lineWidth = 1.5;
      ctx.fillRect(-half, -half, 2 * half, 2 * half);
      ctx.strokeRect(-half, -half, 2 * half, 2 * half);
      ctx.restore();
      this.arrow(this.pose.x, this.pose.y, this.pose.yaw, Math.max(14, 0.45 * view.scale), '#b35c00');
    }
  }
}
