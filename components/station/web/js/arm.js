// The arm: pose goals (a form and the named poses), jog mode (drive.js moves the tool while it is
// on), the grippers (open, close with a force), the status with its progress, and the wrench at
// the tool as an arrow.
const FIELDS = ['x', 'y', 'z', 'roll', 'pitch', 'yaw'];

export class ArmPanel {
  constructor(root, socket, send, onJog) {
    this.root = root;
    this.send = send; // send(message): only the driver's go out (main.js)
    this.status = null;
    this.grippers = {};
    this.wrench = null;
    const $ = (sel) => root.querySelector(sel);
    this.el = {
      form: $('#arm-form'), named: $('#arm-named'), jog: $('#arm-jog'), state: $('#arm-state'),
      progress: $('#arm-progress'), result: $('#arm-result'), wrench: $('#arm-wrench'),
      wrenchText: $('#arm-wrench-text'),
    };
    this.el.form.addEventListener('submit', (e) => {
      e.preventDefault();
      const m = { type: 'arm_pose' };
      for (const f of FIELDS) m[f] = Number(this.el.form.elements[f].value);
      if (FIELDS.some((f) => !Number.isFinite(m[f]))) {
        this.el.result.textContent = 'the pose needs six numbers';
        return;
      }
      this.send(m);
    });
    this.el.jog.addEventListener('change', () => onJog(this.el.jog.checked));
    for (const g of ['gripper', 'base_gripper']) {
      const row = root.querySelector(`[data-gripper="${g}"]`);
      const force = row.querySelector('input[type=range]');
      const forceText = row.querySelector('.force-value');
      force.addEventListener('input', () => {
        forceText.textContent = Number(force.value) === 0 ? 'default' : `${force.value} N`;
      });
      row.querySelector('.open').addEventListener('click', () =>
        this.send({ type: 'gripper', gripper: g, action: 'open', force: Number(force.value) }));
      row.querySelector('.close').addEventListener('click', () =>
        this.send({ type: 'gripper', gripper: g, action: 'close', force: Number(force.value) }));
      this.grippers[g] = { row, force, text: row.querySelector('.gripper-state') };
    }
    socket.on('welcome', (m) => this.welcome(m));
    socket.on('arm', (m) => this.showStatus(m));
    socket.on('gripper', (m) => this.showGripper(m));
    socket.on('wrench', (m) => this.showWrench(m));
  }

  welcome(m) {
    this.el.named.replaceChildren(
      ...m.named_poses.map((name) => {
        const b = document.createElement('button');
        b.type = 'button';
        b.textContent = name.replaceAll('_', ' ');
        b.addEventListener('click', () => this.send({ type: 'arm_named', name }));
        return b;
      }),
    );
    for (const g of Object.values(this.grippers)) {
      g.force.max = String(m.limits.max_gripper_force);
    }
  }

  showStatus(m) {
    this.status = m;
    this.el.state.textContent = m.goal ? `${m.state} (${m.goal} goal #${m.goal_id})` : m.state;
    this.el.progress.value = Number.isFinite(m.progress) ? m.progress : 0;
    this.el.result.textContent = m.result ? `last goal: ${m.result}${m.reason ? ` — ${m.reason}` : ''}` : '';
  }

  showGripper(m) {
    const g = this.grippers[m.name];
    if (!g) return;
    g.state = m;
    const parts = [m.state, `${(m.width * 1000).toFixed(0)} mm`, `${m.force.toFixed(1)} N`];
    if (m.grasped) parts.push(`holding ${(m.object_width * 1000).toFixed(0)} mm`);
    g.text.textContent = parts.join(' · ');
    g.row.classList.toggle('grasped', !!m.grasped);
  }

  // The tool's force as an arrow seen from above (fx forward = up, fy left = left), fz as a bar.
  showWrench(m) {
    this.wrench = m;
    const c = this.el.wrench, ctx = c.getContext('2d');
    const w = c.width, h = c.height, cx = w / 2 - 10, cy = h / 2;
    ctx.clearRect(0, 0, w, h);
    ctx.strokeStyle = '#aaa';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.arc(cx, cy, Math.min(cx, cy) - 4, 0, 2 * Math.PI);
    ctx.stroke();
    const scale = (Math.min(cx, cy) - 6) / 40; // 40 N reaches the circle
    const clampLen = (v) => Math.max(-40, Math.min(40, v)) * scale;
    const ex = cx - clampLen(m.fy), ey = cy - clampLen(m.fx);
    ctx.strokeStyle = '#c03030';
    ctx.lineWidth = 3;
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(ex, ey);
    ctx.stroke();
    ctx.fillStyle = '#c03030';
    ctx.fillRect(w - 12, cy, 8, -clampLen(m.fz));
    ctx.strokeStyle = '#aaa';
    ctx.strokeRect(w - 12, cy - 40 * scale, 8, 80 * scale);
    this.el.wrenchText.textContent =
      `F ${m.fx.toFixed(1)} ${m.fy.toFixed(1)} ${m.fz.toFixed(1)} N · ` +
      `T ${m.tx.toFixed(2)} ${m.ty.toFixed(2)} ${m.tz.toFixed(2)} N·m`;
  }
}
