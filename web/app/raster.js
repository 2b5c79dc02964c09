// The map's rasters, pure and without the DOM (tested under node): colour ramps painted
// straight into RGBA pixels, the colouring of each grid layer, the value range and scaling
// of a slice, and isobaths by marching squares, every level in one pass over the cells.
// The page's first drawing colours and contours the whole mission grid before it is
// ready, in code the engine has not optimised yet, so these loops allocate nothing per
// pixel, and per cell only where an isobath crosses it (the per-pixel colour arrays and
// the pass per isobath level were 45–60 ms of the page's start on this machine).
/** @typedef {[number, number]} LonLat  degrees */
/** @typedef {[number, number[]][]} Stops  (value, RGB) pairs, values increasing */
/**
 * Paints a cell's value `v` into `px` at byte `o` (RGBA), or leaves it clear.
 * @typedef {(v: any, px: Uint8ClampedArray, o: number) => void} Paint
 */

/** Depths (m) of the isobaths drawn on the relief. */
export const ISOBATHS_M = [20, 50, 100, 200, 500, 1000, 2000, 3000];
/** @type {Stops} */
const OCEAN = [[0, [214, 240, 246]], [50, [160, 210, 228]], [200, [104, 170, 206]], [1000, [55, 110, 170]], [3500, [30, 50, 110]]];
/** @type {Stops} */
const LAND = [[0, [196, 214, 160]], [200, [170, 160, 110]], [1500, [150, 120, 90]]];
/** A perceptual blue–yellow ramp (viridis-like) over [0, 1]. @type {Stops} */
const VALUE = [[0, [68, 1, 84]], [0.25, [59, 82, 139]], [0.5, [33, 145, 140]], [0.75, [94, 201, 98]], [1, [253, 231, 37]]];
/** Masks: 1 shallow, 2 land, 3 no-go (RGBA); ocean and no data stay clear. */
const TINT = [null, [240, 170, 60, 120], [120, 100, 70, 90], [200, 30, 30, 130]];
/**
 * Segments' colours: none of the masks' orange, brown or red (an orange corridor read as
 * shallow water), each unlike its neighbours on the blue ocean.
 */
const SEGMENT = [[100, 40, 220], [44, 160, 44], [227, 119, 194], [23, 190, 207], [255, 255, 255], [0, 100, 0]];

/**
 * Writes the colour of `x` on `stops` (linear between stops, the end colours beyond them)
 * into `px` at `o`, with opacity `alpha`.
 * @param {Stops} stops
 * @param {number} x
 * @param {Uint8ClampedArray | number[]} px
 * @param {number} o
 * @param {number} alpha
 */
export function rampInto(stops, x, px, o, alpha) {
  let c0 = stops[stops.length - 1][1], c1 = c0, f = 0;
  if (x <= stops[0][0]) c0 = c1 = stops[0][1];
  else {
    for (let k = 1; k < stops.length; k++) {
      const s1 = stops[k];
      if (x <= s1[0]) {
        const s0 = stops[k - 1];
        c0 = s0[1]; c1 = s1[1]; f = (x - s0[0]) / (s1[0] - s0[0]);
        break;
      }
    }
  }
  px[o] = c0[0] + f * (c1[0] - c0[0]);
  px[o + 1] = c0[1] + f * (c1[1] - c0[1]);
  px[o + 2] = c0[2] + f * (c1[2] - c0[2]);
  px[o + 3] = alpha;
}

/**
 * Paints `f` on the value ramp, clamped to [0, 1], into `px` at `o` with opacity `alpha`.
 * @param {number} f
 * @param {Uint8ClampedArray | number[]} px
 * @param {number} o
 * @param {number} alpha
 */
function valueInto(f, px, o, alpha) {
  rampInto(VALUE, Math.min(1, Math.max(0, f)), px, o, alpha);
}

/** A colour (RGB, unrounded) for a value in [0, 1] on the value ramp; clamped outside. */
export function valueColour(/** @type {number} */ f) {
  const px = [0, 0, 0, 0];
  valueInto(f, px, 0, 255);
  return px.slice(0, 3);
}

/**
 * How each grid layer is coloured: relief (m, positive down; grey where missing), point
 * classes, a scaled science role or the reference (null: clear), segment indices (−1:
 * outside every segment, darkened). Named, since the map caches an image per paint name.
 * @type {Record<"relief" | "classes" | "science" | "reference" | "segments", Paint>}
 */
export const PAINT = {
  relief(d, px, o) {
    if (Number.isFinite(d)) rampInto(d > 0 ? OCEAN : LAND, d > 0 ? d : -d, px, o, 255);
    else { px[o] = 220; px[o + 1] = 220; px[o + 2] = 220; px[o + 3] = 255; }
  },
  classes(k, px, o) {
    const t = TINT[k];
    if (t) { px[o] = t[0]; px[o + 1] = t[1]; px[o + 2] = t[2]; px[o + 3] = t[3]; }
  },
  science(v, px, o) {
    if (v != null) valueInto(v, px, o, 150);
  },
  reference(v, px, o) {
    if (v != null) valueInto(v, px, o, 170);
  },
  segments(k, px, o) {
    if (k < 0) { px[o] = 15; px[o + 1] = 23; px[o + 2] = 42; px[o + 3] = 90; return; }
    const c = SEGMENT[k % SEGMENT.length];
    px[o] = c[0]; px[o + 1] = c[1]; px[o + 2] = c[2]; px[o + 3] = 110;
  },
};

/**
 * The map legend's swatches (CSS colours) as the map draws them: the water ramp, and the
 * shallow-water and land tints as they look over the relief beneath them (10 m deep, 50 m
 * high), composited as the canvas does; a tint's own colour on its own looks like neither.
 * @returns {{deep: string, shallow: string, land: string}}
 */
export function legendColours() {
  const over = (/** @type {number} */ depth_m, /** @type {number} */ cls) => {
    const base = new Uint8ClampedArray(4), tint = new Uint8ClampedArray(4);
    PAINT.relief(depth_m, base, 0);
    PAINT.classes(cls, tint, 0);
    const a = tint[3] / 255;
    return `rgb(${[0, 1, 2].map((k) => Math.round(tint[k] * a + base[k] * (1 - a))).join(", ")})`;
  };
  const water = OCEAN.map(([, c], k) => `rgb(${c.join(", ")}) ${Math.round((100 * k) / (OCEAN.length - 1))}%`);
  return { deep: `linear-gradient(90deg, ${water.join(", ")})`, shallow: over(10, 1), land: over(-50, 2) };
}

/**
 * RGBA pixels of a row-major grid (longitude fastest, south first), north up.
 * @param {ArrayLike<number | null>} values
 * @param {number} nx
 * @param {number} ny
 * @param {Paint} paint
 * @param {Uint8ClampedArray} px  nx × ny × 4 bytes, clear
 */
export function paintGrid(values, nx, ny, paint, px) {
  for (let j = 0; j < ny; j++) {
    const row = (ny - 1 - j) * nx;
    for (let i = 0; i < nx; i++) paint(values[j * nx + i], px, (row + i) * 4);
  }
}

/**
 * The row-major index of the grid node nearest (`lon`, `lat`) in degrees, or -1 outside
 * the grid (half a step beyond its edge nodes).
 * @param {import("./types.js").Geometry} g
 * @param {number} lon
 * @param {number} lat
 */
export function nearestNode(g, lon, lat) {
  const i = Math.round((lon - g.lon.start) / g.lon.step), j = Math.round((lat - g.lat.start) / g.lat.step);
  return i >= 0 && j >= 0 && i < g.lon.len && j < g.lat.len ? j * g.lon.len + i : -1;
}

/** The smallest and largest defined value of a slice: the range its colours span. */
export function valueRange(/** @type {(number | null)[]} */ values) {
  const defined = /** @type {number[]} */ (values.filter((v) => v != null));
  return [Math.min(...defined), Math.max(...defined)];
}

/**
 * A slice `{n, domain, values}` from the worker as a map layer, values scaled to [0, 1];
 * returns the layer and the range it was scaled from.
 * @param {import("./types.js").FieldSlice} f
 * @param {string} stamp
 */
export function sliceLayer(f, stamp) {
  const [lo, hi] = valueRange(f.values);
  const d = f.domain, step = [(d.east_deg - d.west_deg) / f.n, (d.north_deg - d.south_deg) / f.n];
  const layer = {
    geometry: { lon: { start: d.west_deg + step[0] / 2, step: step[0], len: f.n }, lat: { start: d.south_deg + step[1] / 2, step: step[1], len: f.n } },
    values: f.values.map((v) => (v == null ? null : hi > lo ? (v - lo) / (hi - lo) : 0)),
    stamp,
  };
  return { layer, lo, hi };
}

/**
 * Contour segments of `values` (row-major nx × ny; null, undefined or not finite: no data,
 * and no segment in a cell touching it) at each of `levels`, in fractional grid indices:
 * per level, in cell order, the edge crossings of each cell the level passes through (two,
 * or four as two segments at a saddle).
 * @param {ArrayLike<number | null>} values
 * @param {number} nx
 * @param {number} ny
 * @param {number[]} levels
 * @returns {[number, LonLat[][]][]}
 */
export function contourLevels(values, nx, ny, levels) {
  /** @type {LonLat[][][]} */
  const segs = levels.map(() => []);
  const nl = levels.length;
  // The cell's corners anticlockwise from (i, j): their offsets, and their values, reused
  // for every cell; along a row the east corners become the next cell's west ones.
  const DX = [0, 1, 1, 0], DY = [0, 0, 1, 1];
  const v = [0, 0, 0, 0];
  for (let j = 0; j < ny - 1; j++) {
    let k = j * nx;
    let a1 = values[k], a2 = values[k + nx];
    for (let i = 0; i < nx - 1; i++, k++) {
      const a0 = a1, a3 = a2;
      a1 = values[k + 1]; a2 = values[k + nx + 1];
      if (a0 == null || a1 == null || a2 == null || a3 == null) continue;
      const v0 = +a0, v1 = +a1, v2 = +a2, v3 = +a3;
      const lo = Math.min(v0, v1, v2, v3), hi = Math.max(v0, v1, v2, v3);
      if (!(Number.isFinite(lo) && Number.isFinite(hi))) continue;
      for (let l = 0; l < nl; l++) {
        const level = levels[l];
        // Some corner below the level and some not.
        if (!(lo < level && level <= hi)) continue;
        v[0] = v0; v[1] = v1; v[2] = v2; v[3] = v3;
        /** @type {LonLat[]} */
        const pts = [];
        for (let e = 0; e < 4; e++) {
          const f = (e + 1) % 4, a = v[e], b = v[f];
          if ((a < level) !== (b < level)) {
            const t = (level - a) / (b - a);
            pts.push([i + DX[e] + t * (DX[f] - DX[e]), j + DY[e] + t * (DY[f] - DY[e])]);
          }
        }
        if (pts.length === 2) segs[l].push(pts);
        else if (pts.length === 4) segs[l].push([pts[0], pts[1]], [pts[2], pts[3]]);
      }
    }
  }
  return levels.map((z, l) => [z, segs[l]]);
}
