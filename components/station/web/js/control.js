// One driver at a time: who drives, and take / release / hand over. Pages that do not drive are
// view-only (their commands are not sent; the station would refuse them anyway).
export class Control {
  constructor(root, socket) {
    this.socket = socket;
    this.you = null;
    this.driver = null;
    this.clients = [];
    this.listeners = [];
    const $ = (sel) => root.querySelector(sel);
    this.el = { who: $('#control-who'), take: $('#control-take'), release: $('#control-release'),
      handTo: $('#control-hand-to'), handOver: $('#control-hand-over') };
    this.el.take.addEventListener('click', () => socket.send({ type: 'control', action: 'take' }));
    this.el.release.addEventListener('click', () => socket.send({ type: 'control', action: 'release' }));
    this.el.handOver.addEventListener('click', () => {
      const to = Number(this.el.handTo.value);
      if (Number.isInteger(to)) socket.send({ type: 'control', action: 'hand_over', to });
    });
    socket.on('welcome', (m) => {
      this.you = m.client;
    });
    // The first page takes control: on the first control state after each (re)connect, a page
    // asks for it if nobody drives (a driver whose link blinked gets it back if it is still free).
    // After that only the buttons ask: a page never grabs control that another just released.
    this.takeOnConnect = true;
    socket.on('control', (m) => {
      if (this.takeOnConnect) {
        this.takeOnConnect = false;
        if (m.driver === null) socket.send({ type: 'control', action: 'take' });
      }
      this.you = m.you;
      this.driver = m.driver;
      this.clients = m.clients;
      this.update();
    });
    socket.onState((state) => {
      if (state === 'open') this.takeOnConnect = true;
      if (state !== 'open') {
        this.driver = null;
        this.update();
      }
    });
  }

  get isDriver() {
    return this.you !== null && this.driver === this.you;
  }

  onChange(fn) {
    this.listeners.push(fn);
  }

  update() {
    const { el } = this;
    el.who.textContent =
      this.driver === null ? 'nobody drives' : this.isDriver ? `you drive (page ${this.you})` : `page ${this.driver} drives; you watch (page ${this.you})`;
    el.take.disabled = this.driver !== null;
    el.release.disabled = !this.isDriver;
    const others = this.clients.filter((c) => c !== this.you);
    el.handTo.replaceChildren(...others.map((c) => new Option(`page ${c}`, String(c))));
    el.handOver.disabled = !this.isDriver || others.length === 0;
    el.handTo.disabled = el.handOver.disabled;
    document.body.classList.toggle('view-only', !this.isDriver);
    for (const fn of this.listeners) fn(this.isDriver);
  }
}
