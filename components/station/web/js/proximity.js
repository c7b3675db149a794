// The proximity ring: 12 sectors around the robot coloured by the nearest obstacle in each
// (proximity_math.js), and the collision monitor's state in words.
import { SECTORS, monitorState, sectorArc, sectorColour, sectorFill } from './proximity_math.js';

export class ProximityRing {
  constructor(canvas, words, socket) {
    this.canvas = canvas;
    this.words = words;
    this.sectors = new Array(SECTORS).fill(null);
    this.state = monitorState('');
    socket.on('proximity', (m) => {
      this.sectors = m.sectors;
      this.state = monitorState(m.state);
      this.draw();
    });
    this.draw();
  }

  draw() {
    const c = this.canvas, ctx = c.getContext('2d');
    const w = c.width, h = c.height, cx = w / 2, cy = h / 2;
    const outer = Math.min(cx, cy) - 4, inner = outer * 0.38;
    ctx.clearRect(0, 0, w, h);
    for (let k = 0; k < SECTORS; ++k) {
      const d = this.sectors[k];
      const { start, end } = sectorArc(k);
      const r = inner + (outer - inner) * sectorFill(d);
      ctx.beginPath();
      ctx.arc(cx, cy, r, start + 0.03, end - 0.03);
      ctx.arc(cx, cy, inner, end - 0.03, start + 0.03, true);
      ctx.closePath();
      ctx.fillStyle = sectorColour(d);
      ctx.fill();
      if (d !== null && Number.isFinite(d)) {
        const mid = (start + end) / 2, tr = (inner + outer) / 2 + 6;
        ctx.fillStyle = '#111';
        ctx.font = '10px sans-serif';
        ctx.textAlign = 'center';
        ctx.fillText(d.toFixed(1), cx + tr * Math.cos(mid), cy + tr * Math.sin(mid) + 3);
      }
    }
    // The robot, forward up.
    ctx.fillStyle = '#555';
    ctx.fillRect(cx - inner * 0.5, cy - inner * 0.6, inner, inner * 1.2);
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.moveTo(cx, cy - inner * 0.5);
    ctx.lineTo(cx - inner * 0.25, cy);
    ctx.lineTo(cx + inner * 0.25, cy);
    ctx.fill();
    this.words.textContent = this.state.words;
    this.words.dataset.level = this.state.level;
  }
}
