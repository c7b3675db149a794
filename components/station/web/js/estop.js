// The emergency stop: the button and the Space key engage it (from any page: anyone watching may
// stop the robot); only the driver's explicit Release lets go. The station's `estop` says which.
export class EmergencyStop {
  constructor(button, release, banner, socket, isDriver) {
    this.engaged = null;
    this.socket = socket;
    this.release = release;
    this.banner = banner;
    this.isDriver = isDriver;
    button.addEventListener('click', () => this.engage());
    release.addEventListener('click', () => socket.send({ type: 'estop', engaged: false }));
    window.addEventListener('keydown', (e) => {
      if (e.code !== 'Space' || e.repeat) return;
      const t = e.target;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA')) return;
      e.preventDefault();
      this.engage();
    });
    // A focused button would take Space's keyup as a click: Space is the stop, nothing else.
    window.addEventListener('keyup', (e) => {
      if (e.code === 'Space') e.preventDefault();
    });
    socket.on('estop', (m) => {
      this.engaged = m.engaged;
      this.update();
    });
  }

  engage() {
    this.socket.send({ type: 'estop', engaged: true });
  }

  update() {
    document.body.classList.toggle('estopped', this.engaged === true);
    this.banner.hidden = this.engaged !== true;
    this.release.disabled = !(this.engaged && this.isDriver());
  }
}
