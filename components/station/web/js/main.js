// The page's entry: reads the token from the URL, opens the socket, and wires the panels.
import { StationSocket } from './socket.js';
import { startClockSync } from './clock_sync.js';
import { Video } from './video.js';
import { XrView } from './xr.js';
import { Head } from './head.js';
import { Drive } from './drive.js';
import { MapPanel } from './map_view.js';
import { ArmPanel } from './arm.js';
import { ProximityRing } from './proximity.js';
import { Haptics } from './haptics.js';
import { EmergencyStop } from './estop.js';
import { StatePanel } from './state_panel.js';
import { Control } from './control.js';

const $ = (sel) => document.querySelector(sel);
const token = new URLSearchParams(location.search).get('token') ?? '';
const scheme = location.protocol === 'https:' ? 'wss' : 'ws';
const socket = new StationSocket(`${scheme}://${location.host}/ws?token=${encodeURIComponent(token)}`);
const clock = startClockSync(socket);
const control = new Control($('#control'), socket);
const isDriver = () => control.isDriver;
let limits = null;
const errors = [];

// A command that moves the robot goes out only from the driver's page.
function sendAsDriver(message) {
  if (!control.isDriver) {
    note(`view only: ${message.type} not sent (take control first)`);
    return false;
  }
  return socket.send(message);
}

function note(text) {
  const li = document.createElement('li');
  li.textContent = `${new Date().toLocaleTimeString()} ${text}`;
  const log = $('#messages');
  log.prepend(li);
  while (log.children.length > 6) log.lastChild.remove();
}

socket.onState((state, detail) => {
  const el = $('#link');
  el.dataset.state = state;
  el.textContent = state === 'open' ? 'connected' : detail ?? state;
});
socket.on('welcome', (m) => {
  limits = m.limits;
  $('#speed-note').textContent =
    `base ≤ ${m.limits.max_linear_speed} m/s, ${m.limits.max_angular_speed} rad/s`;
});
socket.on('error', (m) => {
  errors.push(m);
  if (errors.length > 50) errors.shift();
  note(`station refused ${m.for ?? 'a message'}: ${m.reason}`);
});

const video = new Video($('#video'), socket, clock);
const head = new Head($('#video'), socket, clock, isDriver);
const xr = new XrView($('#xr-enter'), video, (q) => head.set(q, 'xr'), (on) => {
  $('#video-mode').disabled = on;
});
const drive = new Drive(socket, () => limits, isDriver);
const mapPanel = new MapPanel($('#map'), socket, (goal) => sendAsDriver({ type: 'goal', ...goal }));
const arm = new ArmPanel($('#arm'), socket, sendAsDriver, (on) => {
  drive.setMode(on ? 'jog' : 'drive');
  $('#drive-help').dataset.mode = on ? 'jog' : 'drive';
});
new ProximityRing($('#proximity'), $('#proximity-words'), socket);
const haptics = new Haptics($('#haptic'), socket);
const estop = new EmergencyStop($('#estop'), $('#estop-release'), $('#estop-banner'), socket, isDriver);
control.onChange(() => estop.update());
new StatePanel($('#state'), socket, clock, video);

const modeSelect = $('#video-mode'), sourceSelect = $('#video-source');
const applyVideo = () => video.setMode(modeSelect.value, sourceSelect.value);
modeSelect.addEventListener('change', applyVideo);
sourceSelect.addEventListener('change', applyVideo);
$('#head-centre').addEventListener('click', () => head.centre());
$('#head-phone').addEventListener('click', () =>
  head.useDeviceOrientation().then(
    () => note('the head follows the phone'),
    (e) => note(`no device orientation: ${e.message}`),
  ));
head.onChange((q, source) => {
  $('#head-source').textContent = source;
});
$('#map-fit').addEventListener('click', () => mapPanel.fit());
$('#nav-cancel').addEventListener('click', () => sendAsDriver({ type: 'cancel' }));
socket.on('nav', (m) => {
  window.mavi.nav = m;
  $('#nav-status').textContent = m.status || '—';
  $('#nav-left').textContent = Number.isFinite(m.distance_left) ? `${m.distance_left.toFixed(2)} m left` : '';
});

// For the browser tests and for a look from the console: the page's state, read-only use.
window.mavi = { socket, clock, video, head, drive, map: mapPanel, arm, haptics, estop, control, xr, errors, diagnostics: null, nav: null };
socket.on('diagnostics', (m) => {
  window.mavi.diagnostics = m;
});
