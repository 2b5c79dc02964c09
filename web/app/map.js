// The 2D map every tab draws on: a plate carrée canvas (aspect corrected by cos φ) with
// relief colouring and isobath contours (raster.js), the GSHHG coastline, and the
// layers a tab adds — mission window, masks, no-go polygons, current vectors, a science
// field, segments, the plan and the executed track. Our own canvas rather than MapLibre:
// the page must work offline from a static host, with no tile server, and every layer
// is a grid or a few polylines we already hold.
import { ISOBATHS_M, PAINT, contourLevels, nearestNode, paintGrid } from "./raster.js";

/** @typedef {[number, number]} LonLat  degrees */
/**
 * A grid layer: values on a regular lon/lat grid (row-major, longitude fastest), with a
 * stamp that changes when the values do; the map caches its image and contours on it.
 * @typedef {{geometry: import("./types.js").Geometry, values: ArrayLike<number | null>, stamp?: string,
 *   cache?: OffscreenCanvas, cacheKey?: string, contours?: [number, LonLat[][]][]}} GridLayer
 */
/**
 * What the map can draw; every layer is optional.
 * @typedef {object} Layers
 * @property {GridLayer} [relief]  the source relief (m, positive down)
 * @property {GridLayer} [mission]  the mission grid's depths
 * @property {GridLayer} [classes]  point classes (1 shallow, 2 land, 3 no-go)
 * @property {GridLayer | null} [segments]  segment index per node, −1 for none
 * @property {GridLayer} [science]  a planner-visible role, scaled to [0, 1]
 * @property {GridLayer} [reference]  the evaluator-only reference, scaled to [0, 1]
 * @property {LonLat[][]} [coast]
 * @property {import("./types.js").Region[]} [noGo]
 * @property {import("./types.js").BoundingBox} [window]
 * @property {LonLat} [deployment]
 * @property {LonLat} [recovery]
 * @property {import("./types.js").CurrentSlice} [currents]
 * @property {LonLat[]} [observations]
 * @property {{points: LonLat[], colour: string, width?: number}[]} [tracks]
 * @property {{at: LonLat, colour: string, label: string, to?: LonLat}[]} [marks]  labelled points of the run (a
 *   prediction, where the glider was, the farthest point off the plan), each with an optional line to another point
 * @property {number[][][]} [otherPlans]
 * @property {LonLat[][]} [otherGliders]
 * @property {(Partial<import("./types.js").Waypoint> & {lon_deg: number, lat_deg: number})[] | null} [plan]  the first glider's waypoints
 * @property {boolean} [planOverBudget]  the route takes longer than the horizon through still water: drawn red
 */
/**
 * What the map tells its owner.
 * @typedef {object} MapCallbacks
 * @property {(box: import("./types.js").BoundingBox) => void} [onWindow]  a window dragged
 * @property {(pts: LonLat[]) => void} [onPolygon]  a no-go polygon closed
 * @property {(wps: NonNullable<Layers["plan"]>, how: string) => void} [onWaypoints]  waypoints added, moved or deleted
 * @property {(lon: number, lat: number) => void} [onStatus]  the position under the pointer (degrees)
 * @property {(at: LonLat) => void} [onPredict]  a prediction marked (in the "predict" mode)
 */

/** Layers a tab turns on (`MissionMap.shown`); the rest are always drawn. */
const TAB_LAYERS = new Set(["currents", "science", "reference", "segments", "tracks", "observations", "marks"]);

export class MissionMap {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {MapCallbacks} callbacks
   */
  constructor(canvas, { onWindow, onPolygon, onWaypoints, onStatus, onPredict }) {
    this.canvas = canvas;
    const g = canvas.getContext("2d");
    if (!g) throw new Error("the map's canvas has no 2D context");
    this.g = g;
    this.cb = { onWindow, onPolygon, onWaypoints, onStatus, onPredict };
    /** @type {Layers} */
    this.layers = {};
    /** @type {Set<string>} */
    this.shown = new Set();
    /** @type {"none" | "window" | "nogo" | "waypoints" | "predict"} */
    this.mode = "none";
    /** @type {"window" | "region"} */
    this.view = "window";
    /** @type {LonLat[]} */
    this.draft = [];
    this.selected = -1;
    /** @type {[number, number, number, number] | null} west, south, east, north */
    this.zoom = null;
    /** @type {LonLat | null} */
    this.panFrom = null;
    /** @type {[LonLat, LonLat] | null} */
    this.dragBox = null;
    /** @type {number | null} */
    this.dragging = null;
    this.moved = false;
    /** @type {{x: number, y: number, w: number}[]} the labels drawn so far in this draw (left, baseline, width) */
    this.labels = [];
    canvas.addEventListener("mousedown", (e) => this.down(e));
    canvas.addEventListener("mousemove", (e) => this.move(e));
    canvas.addEventListener("mouseup", (e) => this.up(e));
    canvas.addEventListener("dblclick", (e) => { e.preventDefault(); this.closePolygon(); });
    canvas.addEventListener("keydown", (e) => this.key(e));
    canvas.addEventListener("wheel", (e) => { e.preventDefault(); this.zoomBy(e.deltaY > 0 ? 1.25 : 0.8, this.at(e)); }, { passive: false });
  }

  /**
   * @template {keyof Layers} K
   * @param {K} name
   * @param {Layers[K]} value
   */
  set(name, value) { this.layers[name] = value; this.draw(); }
  setMode(/** @type {MissionMap["mode"]} */ mode) { this.mode = mode; this.draft = []; this.selected = -1; this.draw(); }
  setView(/** @type {MissionMap["view"]} */ view) { this.view = view; this.zoom = null; this.draw(); }

  /** Zooms by `factor` (< 1 zooms in) about a lon/lat point, or the view's centre. */
  zoomBy(/** @type {number} */ factor, /** @type {LonLat} */ [cx0, cy0] = [NaN, NaN]) {
    const [x0, y0, x1, y1] = this.extent();
    const [cx, cy] = Number.isFinite(cx0) ? [cx0, cy0] : [(x0 + x1) / 2, (y0 + y1) / 2];
    const w = Math.min(20, Math.max(0.02, (x1 - x0) * factor)), h = (w * (y1 - y0)) / (x1 - x0);
    const fx = (cx - x0) / (x1 - x0), fy = (cy - y0) / (y1 - y0);
    this.zoom = [cx - fx * w, cy - fy * h, cx + (1 - fx) * w, cy + (1 - fy) * h];
    this.draw();
  }

  /** Moves the view by a fraction of its size east and north. */
  panBy(/** @type {number} */ fx, /** @type {number} */ fy) {
    const [x0, y0, x1, y1] = this.extent(), dx = fx * (x1 - x0), dy = fy * (y1 - y0);
    this.zoom = [x0 + dx, y0 + dy, x1 + dx, y1 + dy];
    this.draw();
  }

  /** @returns {[number, number, number, number]} west, south, east, north (degrees) */
  extent() {
    if (this.zoom) return this.zoom;
    const w = this.layers.window;
    if (this.view === "window" && w) {
      const mx = 0.12 * (w.east_deg - w.west_deg), my = 0.12 * (w.north_deg - w.south_deg);
      return [w.west_deg - mx, w.south_deg - my, w.east_deg + mx, w.north_deg + my];
    }
    const r = this.layers.relief?.geometry;
    if (!r) return [-98, 18, -80, 31];
    return [r.lon.start, r.lat.start, r.lon.start + r.lon.step * (r.lon.len - 1), r.lat.start + r.lat.step * (r.lat.len - 1)];
  }

  projection() {
    const [x0, y0, x1, y1] = this.extent();
    const c = this.canvas, k0 = Math.cos(((y0 + y1) / 2) * Math.PI / 180);
    const k = Math.min((c.width - 20) / ((x1 - x0) * k0), (c.height - 20) / (y1 - y0));
    const ox = (c.width - (x1 - x0) * k0 * k) / 2, oy = (c.height - (y1 - y0) * k) / 2;
    const X = (/** @type {number} */ lon) => ox + (lon - x0) * k0 * k, Y = (/** @type {number} */ lat) => c.height - oy - (lat - y0) * k;
    /** @returns {LonLat} */
    const inv = (/** @type {number} */ px, /** @type {number} */ py) => [x0 + (px - ox) / (k0 * k), y0 + (c.height - oy - py) / k];
    return { X, Y, inv, metresPerPx: 111320 / k };
  }

  /**
   * @param {GridLayer} grid
   * @param {import("./raster.js").Paint} paint
   */
  gridImage(grid, paint) {
    const { lon, lat } = grid.geometry;
    const img = new ImageData(lon.len, lat.len);
    paintGrid(grid.values, lon.len, lat.len, paint, img.data);
    const off = new OffscreenCanvas(lon.len, lat.len);
    off.getContext("2d")?.putImageData(img, 0, 0);
    return off;
  }

  /**
   * @param {GridLayer} grid
   * @param {import("./raster.js").Paint} paint  one of raster.js `PAINT` (its name keys the cached image)
   */
  drawGrid(grid, paint, smooth = true) {
    const { X, Y } = this.projection(), { lon, lat } = grid.geometry, g = this.g;
    const key = `${paint.name}:${grid.values.length}:${grid.stamp ?? ""}`;
    if (!grid.cache || grid.cacheKey !== key) { grid.cache = this.gridImage(grid, paint); grid.cacheKey = key; }
    const x0 = X(lon.start - lon.step / 2), x1 = X(lon.start + lon.step * (lon.len - 0.5));
    const y1 = Y(lat.start - lat.step / 2), y0 = Y(lat.start + lat.step * (lat.len - 0.5));
    g.imageSmoothingEnabled = smooth;
    g.drawImage(grid.cache, x0, y0, x1 - x0, y1 - y0);
  }

  drawContours(/** @type {GridLayer} */ grid) {
    const { X, Y } = this.projection(), { lon, lat } = grid.geometry, g = this.g;
    if (!grid.contours) {
      grid.contours = contourLevels(grid.values, lon.len, lat.len, ISOBATHS_M);
    }
    g.lineWidth = 0.6;
    for (const [z, segs] of grid.contours) {
      g.strokeStyle = z >= 1000 ? "rgba(20,40,90,0.45)" : "rgba(20,60,110,0.35)";
      g.beginPath();
      for (const [[i0, j0], [i1, j1]] of segs) {
        g.moveTo(X(lon.start + i0 * lon.step), Y(lat.start + j0 * lat.step));
        g.lineTo(X(lon.start + i1 * lon.step), Y(lat.start + j1 * lat.step));
      }
      g.stroke();
    }
  }

  /**
   * @param {number[][]} points  [lon, lat] each
   * @param {string} style
   * @param {number[]} [dash]
   */
  line(points, style, width = 1.5, dash = []) {
    const { X, Y } = this.projection(), g = this.g;
    g.strokeStyle = style; g.lineWidth = width; g.setLineDash(dash); g.beginPath();
    points.forEach(([lon, lat], k) => (k ? g.lineTo(X(lon), Y(lat)) : g.moveTo(X(lon), Y(lat))));
    g.stroke(); g.setLineDash([]);
  }

  /**
   * @param {number[]} at  [lon, lat]
   * @param {string} fill
   * @param {string} [label]
   */
  dot([lon, lat], fill, r = 5, label, left = false) {
    const { X, Y } = this.projection(), g = this.g;
    const x = X(lon), y = Y(lat);
    g.fillStyle = fill; g.beginPath(); g.arc(x, y, r, 0, 2 * Math.PI); g.fill();
    if (!label) return;
    g.fillStyle = "#0c1c30"; g.font = "12px system-ui";
    const w = g.measureText(label).width, h = 13;
    const near = left ? x - 9 - w : x + 7, far = left ? x + 7 : x - 9 - w;
    // Above the dot on its own side first; a label that would cover one already drawn (a
    // guess beside the deployment, two close waypoints) goes below, then to the other side.
    /** @type {[number, number][]} */
    const spots = [[near, y - 6], [near, y + 6 + h], [far, y - 6], [far, y + 6 + h]];
    const clear = (/** @type {[number, number]} */ [sx, sy]) => !this.labels.some((b) => sx < b.x + b.w && b.x < sx + w && sy - h < b.y && b.y - h < sy);
    const [lx, ly] = spots.find(clear) ?? spots[0];
    this.labels.push({ x: lx, y: ly, w });
    g.fillText(label, lx, ly);
  }

  draw() {
    const g = this.g, c = this.canvas;
    this.labels = [];
    const L = /** @type {Layers} */ (Object.fromEntries(Object.entries(this.layers).filter(([k]) => !TAB_LAYERS.has(k) || this.shown.has(k))));
    g.clearRect(0, 0, c.width, c.height);
    g.fillStyle = "#eef3f8"; g.fillRect(0, 0, c.width, c.height);
    const { X, Y } = this.projection();
    const relief = this.view === "window" && L.mission ? L.mission : L.relief;
    if (relief) {
      this.drawGrid(relief, PAINT.relief);
      this.drawContours(relief);
    }
    if (L.classes && this.view === "window") this.drawGrid(L.classes, PAINT.classes, false);
    if (L.science) this.drawGrid(L.science, PAINT.science);
    if (L.reference) {
      this.drawGrid(L.reference, PAINT.reference);
      g.fillStyle = "rgba(160,20,20,0.9)"; g.font = "bold 13px system-ui";
      g.fillText("EVALUATOR-ONLY REFERENCE (shown after scoring)", 12, 20);
    }
    // Outside every segment is darkened, so a corridor or a reachable region is seen at once.
    if (L.segments) this.drawGrid(L.segments, PAINT.segments, false);
    for (const part of L.coast || []) this.line(part, "#3b3b3b", 0.8);
    for (const zone of L.noGo || []) {
      this.line([...zone.polygon, zone.polygon[0]].map((p) => [p.lon_deg, p.lat_deg]), "#c81e1e", 2);
      const p = zone.polygon[0];
      this.dot([p.lon_deg, p.lat_deg], "#c81e1e", 3, zone.name);
    }
    if (this.draft.length) this.line(this.draft, "#c81e1e", 1.5, [4, 3]);
    if (L.window) {
      const w = L.window;
      this.line([[w.west_deg, w.south_deg], [w.east_deg, w.south_deg], [w.east_deg, w.north_deg], [w.west_deg, w.north_deg], [w.west_deg, w.south_deg]], "#111", 1.5, [6, 4]);
    }
    if (this.dragBox) {
      const [a, b] = this.dragBox;
      this.line([a, [b[0], a[1]], b, [a[0], b[1]], a], "#0b6bcb", 2);
    }
    if (L.currents) this.drawVectors(L.currents);
    if (L.observations) {
      for (const o of L.observations) this.dot(o, "rgba(120,40,160,0.45)", 1.5);
    }
    for (const t of L.tracks || []) this.line(t.points, t.colour, t.width || 2);
    for (const m of L.marks || []) {
      if (m.to) this.line([m.at, m.to], m.colour, 1.5, [2, 3]);
      this.dot(m.at, m.colour, 5, m.label);
    }
    for (const other of L.otherPlans || []) this.line(other, "#7a8799", 1.2, [3, 4]);
    for (const [dep, rec] of L.otherGliders || []) { this.dot(dep, "#1a8f3c", 4); this.dot(rec, "#c2410c", 4); }
    if (L.plan) {
      const pts = L.plan.map((w) => [w.lon_deg, w.lat_deg]);
      if (L.deployment) pts.unshift(L.deployment);
      // The glider homes to its recovery point after the last waypoint: that leg is flown too.
      if (L.recovery) pts.push(L.recovery);
      this.line(pts, L.planOverBudget ? "#c2410c" : "#44546a", L.planOverBudget ? 2.5 : 1.5, [6, 4]);
      const { metresPerPx } = this.projection();
      L.plan.forEach((w, k) => {
        g.strokeStyle = k === this.selected ? "#c2410c" : "#44546a";
        g.beginPath(); g.arc(X(w.lon_deg), Y(w.lat_deg), Math.max(3, (w.acceptance_radius_m ?? 0) / metresPerPx), 0, 2 * Math.PI); g.stroke();
        this.dot([w.lon_deg, w.lat_deg], k === this.selected ? "#c2410c" : "#44546a", 3, `${k + 1}`, true);
      });
    }
    if (L.deployment) this.dot(L.deployment, "#1a8f3c", 6, "deployment");
    if (L.recovery) this.dot(L.recovery, "#c2410c", 6, "recovery");
    this.drawScale();
  }

  drawVectors(/** @type {import("./types.js").CurrentSlice} */ v) {
    const { X, Y } = this.projection(), g = this.g, c = this.canvas;
    const scalePx = 80; // pixels per 1 m/s
    g.strokeStyle = g.fillStyle = "#0a3d62"; g.lineWidth = 1.2;
    const arrow = (/** @type {number} */ x, /** @type {number} */ y, /** @type {number} */ dx, /** @type {number} */ dy) => {
      g.beginPath(); g.moveTo(x, y); g.lineTo(x + dx, y + dy); g.stroke();
      const a = Math.atan2(dy, dx);
      g.beginPath(); g.moveTo(x + dx, y + dy);
      g.lineTo(x + dx - 5 * Math.cos(a - 0.4), y + dy - 5 * Math.sin(a - 0.4));
      g.lineTo(x + dx - 5 * Math.cos(a + 0.4), y + dy - 5 * Math.sin(a + 0.4)); g.closePath(); g.fill();
    };
    // A field's values over land (a model's, or a generator's that ignores the coast) are
    // never felt by a glider: no arrow where the mission grid's nearest node is land.
    const cls = this.layers.classes, gg = cls?.geometry;
    const onLand = (/** @type {number} */ lon, /** @type {number} */ lat) => {
      const k = cls && gg ? nearestNode(gg, lon, lat) : -1;
      return k >= 0 && cls?.values[k] === 2;
    };
    for (let k = 0; k < v.lon.length; k++) {
      const u = v.u[k], w = v.v[k];
      if (u == null || w == null || onLand(v.lon[k], v.lat[k])) continue;
      arrow(X(v.lon[k]), Y(v.lat[k]), u * scalePx, -w * scalePx);
    }
    g.fillStyle = "rgba(255,255,255,0.85)"; g.fillRect(c.width - 150, c.height - 28, 142, 20);
    g.fillStyle = g.strokeStyle = "#0a3d62";
    arrow(c.width - 144, c.height - 18, 0.5 * scalePx, 0);
    g.font = "12px system-ui"; g.fillText("0.5 m/s", c.width - 60, c.height - 14);
  }

  drawScale() {
    const { metresPerPx } = this.projection(), g = this.g, c = this.canvas;
    const km = [1, 2, 5, 10, 20, 50, 100, 200, 500].find((k) => (k * 1000) / metresPerPx > 60) || 500;
    const px = (km * 1000) / metresPerPx;
    g.fillStyle = "rgba(255,255,255,0.8)"; g.fillRect(8, c.height - 28, px + 50, 20);
    g.strokeStyle = "#111"; g.lineWidth = 2; g.beginPath(); g.moveTo(14, c.height - 14); g.lineTo(14 + px, c.height - 14); g.stroke();
    g.fillStyle = "#111"; g.font = "12px system-ui"; g.fillText(`${km} km`, 20 + px, c.height - 10);
  }

  /** The lon/lat under a mouse event. */
  at(/** @type {MouseEvent} */ e) {
    const r = this.canvas.getBoundingClientRect();
    const px = ((e.clientX - r.left) * this.canvas.width) / r.width, py = ((e.clientY - r.top) * this.canvas.height) / r.height;
    return this.projection().inv(px, py);
  }

  /** The index of the waypoint within 10 px of `p`, or −1. */
  nearest(/** @type {LonLat} */ p) {
    const { X, Y } = this.projection(), plan = this.layers.plan || [];
    let best = -1, bestD = 10;
    plan.forEach((w, k) => {
      const d = Math.hypot(X(w.lon_deg) - X(p[0]), Y(w.lat_deg) - Y(p[1]));
      if (d < bestD) { best = k; bestD = d; }
    });
    return best;
  }

  down(/** @type {MouseEvent} */ e) {
    const p = this.at(e);
    this.canvas.focus();
    if (this.mode === "none") this.panFrom = p;
    if (this.mode === "window") this.dragBox = [p, p];
    else if (this.mode === "waypoints") {
      const k = this.nearest(p);
      if (k >= 0) { this.selected = k; this.dragging = k; this.draw(); }
    }
  }

  move(/** @type {MouseEvent} */ e) {
    const p = this.at(e);
    this.cb.onStatus?.(p[0], p[1]);
    if (this.panFrom && e.buttons) {
      const [x0, y0, x1, y1] = this.extent(), dx = this.panFrom[0] - p[0], dy = this.panFrom[1] - p[1];
      this.zoom = [x0 + dx, y0 + dy, x1 + dx, y1 + dy];
      this.draw();
      return;
    }
    if (this.dragBox) { this.dragBox[1] = p; this.draw(); }
    if (this.dragging != null && this.dragging >= 0) {
      const plan = this.layers.plan || [];
      plan[this.dragging] = { ...plan[this.dragging], lon_deg: p[0], lat_deg: p[1] };
      this.moved = true; this.draw();
    }
  }

  up(/** @type {MouseEvent} */ e) {
    const p = this.at(e);
    this.panFrom = null;
    if (this.dragBox) {
      const [a, b] = this.dragBox; this.dragBox = null;
      const box = { west_deg: Math.min(a[0], b[0]), south_deg: Math.min(a[1], b[1]), east_deg: Math.max(a[0], b[0]), north_deg: Math.max(a[1], b[1]) };
      if (box.east_deg - box.west_deg > 0.01 && box.north_deg - box.south_deg > 0.01) this.cb.onWindow?.(box);
      this.draw();
    } else if (this.mode === "predict") {
      this.cb.onPredict?.(p);
    } else if (this.mode === "nogo") {
      this.draft.push(p); this.draw();
    } else if (this.mode === "waypoints") {
      if (this.dragging != null && this.dragging >= 0 && this.moved) this.cb.onWaypoints?.(this.layers.plan || [], "moved");
      else if (this.dragging == null || this.dragging < 0) {
        // A click adds a waypoint before the last one, which is the recovery leg's end.
        const plan = [...(this.layers.plan || [])];
        plan.splice(Math.max(plan.length - 1, 0), 0, { lon_deg: p[0], lat_deg: p[1] });
        this.cb.onWaypoints?.(plan, "added");
      }
      this.dragging = null; this.moved = false;
    }
  }

  closePolygon() {
    if (this.mode !== "nogo") return;
    const pts = this.draft.slice(0, this.draft.length - (this.draft.length > 3 ? 1 : 0));
    this.draft = [];
    if (pts.length >= 3) this.cb.onPolygon?.(pts);
    this.draw();
  }

  key(/** @type {KeyboardEvent} */ e) {
    const zoomKey = /** @type {Record<string, number>} */ ({ "+": 0.8, "=": 0.8, "-": 1.25 })[e.key];
    if (zoomKey) { e.preventDefault(); this.zoomBy(zoomKey); }
    const pan = /** @type {Record<string, [number, number]>} */ ({ ArrowLeft: [-0.1, 0], ArrowRight: [0.1, 0], ArrowUp: [0, 0.1], ArrowDown: [0, -0.1] })[e.key];
    if (pan) { e.preventDefault(); this.panBy(...pan); }
    if (this.mode === "nogo" && e.key === "Enter") this.closePolygon();
    if (this.mode === "nogo" && e.key === "Escape") { this.draft = []; this.draw(); }
    if (this.mode === "waypoints" && (e.key === "Delete" || e.key === "Backspace") && this.selected >= 0) {
      const plan = [...(this.layers.plan || [])]; plan.splice(this.selected, 1); this.selected = -1;
      this.cb.onWaypoints?.(plan, "deleted");
    }
  }
}
