// A small protobuf wire-format reader: the fields the page reads of handd's messages, by number.

// One message's fields, each a list of raw values in wire order: numbers for varints (as
// doubles: exact below 2^53, ns timestamps within a microsecond), DataView offsets resolved to
// numbers for fixed64 (double) and fixed32 (float), Uint8Array views for length-delimited ones.
export class Msg {
  constructor(bytes) {
    this.bytes = bytes;
    this.fields = new Map();
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    let i = 0;
    const varint = () => {
      let lo = 0, hi = 0, shift = 0, b;
      do {
        if (i >= bytes.length) throw new Error('truncated varint');
        b = bytes[i++];
        if (shift < 28) lo |= (b & 0x7f) << shift;
        else if (shift === 28) { lo |= (b & 0x0f) << 28; hi |= (b & 0x7f) >> 4; }
        else hi |= (b & 0x7f) << (shift - 32);
        shift += 7;
        if (shift > 70) throw new Error('varint too long');
      } while (b & 0x80);
      return (lo >>> 0) + (hi >>> 0) * 4294967296;
    };
    while (i < bytes.length) {
      const key = varint();
      const field = Math.floor(key / 8), type = key & 7;
      let value;
      if (type === 0) value = varint();
      else if (type === 1) { if (i + 8 > bytes.length) throw new Error('truncated'); value = view.getFloat64(i, true); i += 8; }
      else if (type === 5) { if (i + 4 > bytes.length) throw new Error('truncated'); value = view.getFloat32(i, true); i += 4; }
      else if (type === 2) {
        const n = varint();
        if (i + n > bytes.length) throw new Error('truncated field');
        value = bytes.subarray(i, i + n); i += n;
      } else throw new Error('wire type ' + type);
      let list = this.fields.get(field);
      if (!list) this.fields.set(field, list = []);
      list.push(value);
    }
  }
  has(f) { return this.fields.has(f); }
  num(f, d = 0) { const l = this.fields.get(f); return l ? l[l.length - 1] : d; }
  // A varint that is an int64 / sint: two's complement above 2^63 is negative.
  int(f) { const v = this.num(f); return v >= 9223372036854775808 ? v - 18446744073709551616 : v; }
  bool(f) { return this.num(f) !== 0; }
  msg(f) { const l = this.fields.get(f); return l ? new Msg(l[l.length - 1]) : EMPTY; }
  msgs(f) { const l = this.fields.get(f); return l ? l.map((b) => new Msg(b)) : []; }
  str(f) { const l = this.fields.get(f); return l ? new TextDecoder().decode(l[l.length - 1]) : ''; }
}
const EMPTY = new Msg(new Uint8Array(0));

export const vec3 = (m) => [m.num(1), m.num(2), m.num(3)];
// handd's Quat is w, x, y, z (fields 1..4); an unset one is the identity.
export const quat = (m) => (m.has(1) || m.has(2) || m.has(3) || m.has(4))
  ? [m.num(2), m.num(3), m.num(4), m.num(1)] : [0, 0, 0, 1];
