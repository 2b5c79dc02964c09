// A minimal NetCDF classic (CDF-1) writer for the browser tests: the files the page is
// asked to import are written from closed-form fields, so the test knows every value.
// Supports fixed-size dimensions, text and numeric attributes, float and double variables.
const NC_DIMENSION = 10, NC_VARIABLE = 11, NC_ATTRIBUTE = 12;
const NC_CHAR = 2, NC_FLOAT = 5, NC_DOUBLE = 6;

class Writer {
  constructor() { this.parts = []; this.length = 0; }
  u32(v) { const b = Buffer.alloc(4); b.writeUInt32BE(v); this.push(b); }
  push(b) { this.parts.push(b); this.length += b.length; }
  pad() { const r = this.length % 4; if (r) this.push(Buffer.alloc(4 - r)); }
  name(s) { const b = Buffer.from(s, "utf8"); this.u32(b.length); this.push(b); this.pad(); }
  bytes() { return Buffer.concat(this.parts); }
}

function attributes(w, atts) {
  const entries = Object.entries(atts || {});
  if (!entries.length) { w.u32(0); w.u32(0); return; }
  w.u32(NC_ATTRIBUTE); w.u32(entries.length);
  for (const [k, v] of entries) {
    w.name(k);
    if (typeof v === "string") {
      const b = Buffer.from(v, "utf8");
      w.u32(NC_CHAR); w.u32(b.length); w.push(b); w.pad();
    } else {
      const vals = [].concat(v);
      w.u32(NC_DOUBLE); w.u32(vals.length);
      const b = Buffer.alloc(8 * vals.length);
      vals.forEach((x, i) => b.writeDoubleBE(x, 8 * i));
      w.push(b);
    }
  }
}

function header(dims, vars, begins) {
  const w = new Writer();
  w.push(Buffer.from("CDF\x01", "latin1")); w.u32(0);
  w.u32(NC_DIMENSION); w.u32(dims.length);
  for (const [n, len] of dims) { w.name(n); w.u32(len); }
  w.u32(0); w.u32(0); // no global attributes
  w.u32(NC_VARIABLE); w.u32(vars.length);
  vars.forEach((v, k) => {
    w.name(v.name); w.u32(v.dims.length);
    for (const d of v.dims) w.u32(dims.findIndex(([n]) => n === d));
    attributes(w, v.atts);
    w.u32(v.type === "float" ? NC_FLOAT : NC_DOUBLE);
    w.u32(size(v)); w.u32(begins[k]);
  });
  return w.bytes();
}

function size(v) {
  const n = v.data.length * (v.type === "float" ? 4 : 8);
  return n + ((4 - (n % 4)) % 4);
}

/** `dims`: [[name, length]]; `vars`: [{name, dims: [names], type, atts, data}]. */
export function writeCdf1(dims, vars) {
  const start = header(dims, vars, vars.map(() => 0)).length;
  const begins = [];
  let at = start;
  for (const v of vars) { begins.push(at); at += size(v); }
  const parts = [header(dims, vars, begins)];
  for (const v of vars) {
    const b = Buffer.alloc(size(v));
    v.data.forEach((x, i) => (v.type === "float" ? b.writeFloatBE(x, 4 * i) : b.writeDoubleBE(x, 8 * i)));
    parts.push(b);
  }
  return Buffer.concat(parts);
}

/** Regular axis values. */
export const axis = (start, step, n) => Array.from({ length: n }, (_, i) => start + i * step);

/** Values of `f(t, z, y, x)` in (time, depth, lat, lon) order. */
export function grid4(ts, zs, ys, xs, f) {
  const out = [];
  for (const t of ts) for (const z of zs) for (const y of ys) for (const x of xs) out.push(f(t, z, y, x));
  return out;
}
