// The wire format's pure parts (PROTOCOL.md): binary frames from the station and the page's
// messages to it. No DOM here (unit-tested under node).

export const FRAME_VIDEO = 1;
export const FRAME_MAP = 2;
const HEADER = 8;

// A binary frame: u8 kind, three zero bytes, u32 meta_len (little-endian), meta_len bytes of UTF-8
// JSON, then the payload. Returns {kind, meta, payload (a Uint8Array view, no copy)} or throws
// with the reason when the frame is malformed.
export function parseBinaryFrame(buffer) {
  const bytes = buffer instanceof Uint8Array ? buffer : new Uint8Array(buffer);
  if (bytes.byteLength < HEADER) throw new Error(`binary frame of ${bytes.byteLength} bytes`);
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const kind = view.getUint8(0);
  const metaLen = view.getUint32(4, true);
  if (HEADER + metaLen > bytes.byteLength)
    throw new Error(`binary frame: meta of ${metaLen} bytes in a frame of ${bytes.byteLength}`);
  const text = new TextDecoder().decode(bytes.subarray(HEADER, HEADER + metaLen));
  const meta = JSON.parse(text);
  if (meta === null || typeof meta !== 'object' || Array.isArray(meta))
    throw new Error('binary frame: meta is not an object');
  return { kind, meta, payload: bytes.subarray(HEADER + metaLen) };
}

// The inverse, for tests (the station writes these).
export function makeBinaryFrame(kind, meta, payload) {
  const metaBytes = new TextEncoder().encode(JSON.stringify(meta));
  const out = new Uint8Array(HEADER + metaBytes.length + payload.length);
  const view = new DataView(out.buffer);
  view.setUint8(0, kind);
  view.setUint32(4, metaBytes.length, true);
  out.set(metaBytes, HEADER);
  out.set(payload, HEADER + metaBytes.length);
  return out;
}

// A map frame's metadata checked against its payload: {width, height, resolution, origin, cells}.
export function decodeMap(meta, payload) {
  const { width, height, resolution, origin } = meta;
  if (!Number.isInteger(width) || !Number.isInteger(height) || width <= 0 || height <= 0)
    throw new Error(`map: size ${width} x ${height}`);
  if (!(resolution > 0)) throw new Error(`map: resolution ${resolution}`);
  if (!Array.isArray(origin) || origin.length !== 3 || !origin.every(Number.isFinite))
    throw new Error('map: origin is not [x, y, yaw]');
  if (payload.length !== width * height)
    throw new Error(`map: ${payload.length} cells for ${width} x ${height}`);
  const cells = new Int8Array(payload.buffer, payload.byteOffset, payload.length);
  return { width, height, resolution, origin, stamp: meta.stamp, cells };
}

// The greys of the map: unknown mid grey, free white, occupied black (occupancy 0-100 shades
// between). Writes RGBA into `rgba` (width*height*4), flipping rows so that row 0 of the picture
// is the map's top (the grid's last row): canvas rows go down, the map's y goes up.
export function mapToRgba(map, rgba) {
  const { width, height, cells } = map;
  for (let row = 0; row < height; ++row) {
    const src = (height - 1 - row) * width;
    const dst = row * width * 4;
    for (let col = 0; col < width; ++col) {
      const c = cells[src + col];
      const g = c < 0 ? 160 : Math.round(255 - (Math.min(c, 100) * 255) / 100);
      const i = dst + col * 4;
      rgba[i] = g;
      rgba[i + 1] = g;
      rgba[i + 2] = c < 0 ? 170 : g;
      rgba[i + 3] = 255;
    }
  }
  return rgba;
}
