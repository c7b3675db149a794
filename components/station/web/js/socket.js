// The one WebSocket to the station (PROTOCOL.md): JSON control messages dispatched by `type`,
// binary frames (video, map) by kind. Reconnects after a drop, with a growing pause.
import { parseBinaryFrame } from './protocol.js';

export class StationSocket {
  constructor(url) {
    this.url = url;
    this.handlers = new Map(); // type -> [fn]
    this.binaryHandlers = new Map(); // kind -> [fn]
    this.stateHandlers = [];
    this.ws = null;
    this.state = 'connecting';
    this.retryS = 0.5;
    this.everOpened = false;
    this.connect();
  }

  on(type, fn) {
    if (!this.handlers.has(type)) this.handlers.set(type, []);
    this.handlers.get(type).push(fn);
  }

  onBinary(kind, fn) {
    if (!this.binaryHandlers.has(kind)) this.binaryHandlers.set(kind, []);
    this.binaryHandlers.get(kind).push(fn);
  }

  // fn(state, detail): 'connecting', 'open', 'closed'.
  onState(fn) {
    this.stateHandlers.push(fn);
  }

  get open() {
    return this.ws !== null && this.ws.readyState === WebSocket.OPEN;
  }

  send(message) {
    if (!this.open) return false;
    this.ws.send(JSON.stringify(message));
    return true;
  }

  // A text frame as given (the browser tests send malformed ones through here).
  sendRaw(text) {
    if (!this.open) return false;
    this.ws.send(text);
    return true;
  }

  setState(state, detail) {
    this.state = state;
    for (const fn of this.stateHandlers) fn(state, detail);
  }

  connect() {
    this.setState('connecting');
    const ws = new WebSocket(this.url);
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    ws.onopen = () => {
      this.everOpened = true;
      this.retryS = 0.5;
      this.setState('open');
    };
    ws.onmessage = (event) => this.dispatch(event.data);
    ws.onclose = (event) => {
      if (this.ws !== ws) return;
      this.ws = null;
      // A refused upgrade (wrong token) closes before opening: say so, and retry slowly.
      const detail = this.everOpened ? `closed (${event.code})` : 'refused: is the token in the URL right?';
      this.setState('closed', detail);
      setTimeout(() => this.connect(), this.retryS * 1000);
      this.retryS = Math.min(this.retryS * 2, 5);
    };
  }

  dispatch(data) {
    if (typeof data === 'string') {
      let message;
      try {
        message = JSON.parse(data);
      } catch (e) {
        console.warn('station: a message that is not JSON', e);
        return;
      }
      for (const fn of this.handlers.get(message.type) ?? []) fn(message);
      for (const fn of this.handlers.get('*') ?? []) fn(message);
      return;
    }
    let frame;
    try {
      frame = parseBinaryFrame(data);
    } catch (e) {
      console.warn('station: a bad binary frame:', e.message);
      return;
    }
    for (const fn of this.binaryHandlers.get(frame.kind) ?? []) fn(frame);
  }
}
