// Haptic cues (`haptic` from the station: a contact force, a grasp, the slow zone): a dual-rumble
// on every gamepad that has one, and the same cue shown on the page.

// The rumble of a cue: the strong (low-frequency) motor for contact, a short light buzz of the weak
// one for a grasp, a soft weak pulse in the slow zone. strength in [0, 1].
export function rumbleEffect(cue, strength, durationMs) {
  const s = Math.max(0, Math.min(1, Number.isFinite(strength) ? strength : 0));
  const duration = Math.max(10, Math.min(2000, Number.isFinite(durationMs) ? durationMs : 100));
  if (cue === 'contact') return { duration, strongMagnitude: s, weakMagnitude: 0.3 * s };
  if (cue === 'grasp') return { duration: Math.min(duration, 200), strongMagnitude: 0, weakMagnitude: Math.max(0.5, s) };
  return { duration, strongMagnitude: 0, weakMagnitude: 0.4 * s }; // slow
}

const WORDS = { contact: 'contact force', grasp: 'grasped', slow: 'slow zone' };

export class Haptics {
  constructor(badge, socket) {
    this.badge = badge;
    this.count = 0;
    this.last = null;
    this.timer = null;
    socket.on('haptic', (m) => this.cue(m));
  }

  cue(m) {
    const effect = rumbleEffect(m.cue, m.strength, m.duration_ms);
    ++this.count;
    this.last = { ...m, at: performance.now() };
    if (navigator.getGamepads) {
      for (const pad of navigator.getGamepads()) {
        if (pad && pad.vibrationActuator && pad.vibrationActuator.playEffect)
          pad.vibrationActuator.playEffect('dual-rumble', effect).catch(() => {});
      }
    }
    this.badge.textContent = `${WORDS[m.cue] ?? m.cue} ${Math.round(100 * (m.strength ?? 0))}%`;
    this.badge.dataset.cue = m.cue;
    this.badge.classList.add('on');
    this.badge.style.setProperty('--strength', String(effect.strongMagnitude + effect.weakMagnitude));
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.badge.classList.remove('on'), Math.max(300, effect.duration));
  }
}
