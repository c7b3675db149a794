// Keeps the page's clock mapped to the station's over the socket (clock.js: the maths).
import { ClockSync, nextSyncDelay } from './clock.js';

// The page's clock, s since the epoch (PROTOCOL.md).
export function pageNow() {
  return (performance.timeOrigin + performance.now()) / 1000;
}

export function startClockSync(socket) {
  const sync = new ClockSync(16);
  let taken = 0;
  let timer = null;
  const ask = () => {
    if (socket.send({ type: 'time', t0: pageNow() })) ++taken;
    timer = setTimeout(ask, nextSyncDelay(taken) * 1000);
  };
  socket.on('time', (m) => sync.add(m.t0, m.t1, pageNow()));
  socket.onState((state) => {
    if (state === 'open') {
      sync.samples = [];
      taken = 0;
      clearTimeout(timer);
      ask();
    }
  });
  return {
    sync,
    // Station time now (the page's clock plus the offset).
    now: () => sync.toStation(pageNow()),
  };
}
