// The map's rasters: the relief ramp at and between its stops, the value ramp clamped,
// masks and segments as the legend gives them, north up; isobaths of a cone fall on its
// circles (a closed form), cells touching missing data give none, and several levels in
// one pass give what each level gives alone.
import { test } from "node:test";
import assert from "node:assert/strict";
import { PAINT, contourLevels, legendColours, nearestNode, paintGrid, valueColour } from "../../web/app/raster.js";

/** The RGBA of one value under a paint. */
function rgba(/** @type {import("../../web/app/raster.js").Paint} */ paint, /** @type {any} */ v) {
  const px = new Uint8ClampedArray(4);
  paint(v, px, 0);
  return [...px];
}

test("relief, values, masks and segments are coloured as the legend says", () => {
  assert.deepEqual(rgba(PAINT.relief, 50), [160, 210, 228, 255], "a stop's own colour");
  assert.deepEqual(rgba(PAINT.relief, 125), [132, 190, 217, 255], "halfway from 50 m to 200 m");
  assert.deepEqual(rgba(PAINT.relief, 9000), [30, 50, 110, 255], "past the deepest stop");
  assert.deepEqual(rgba(PAINT.relief, -100), [183, 187, 135, 255], "land: halfway to 200 m up");
  assert.deepEqual(rgba(PAINT.relief, 0), [196, 214, 160, 255], "the shoreline is land's first colour");
  assert.deepEqual(rgba(PAINT.relief, NaN), [220, 220, 220, 255], "no data is grey");
  assert.deepEqual(valueColour(0), [68, 1, 84]);
  assert.deepEqual(valueColour(2), [253, 231, 37], "clamped to the top");
  assert.deepEqual(valueColour(0.125), [63.5, 41.5, 111.5]);
  assert.deepEqual(rgba(PAINT.science, 0.5), [33, 145, 140, 150]);
  assert.deepEqual(rgba(PAINT.science, null), [0, 0, 0, 0], "null (undefined) values stay clear");
  assert.deepEqual(rgba(PAINT.reference, undefined), [0, 0, 0, 0]);
  assert.deepEqual(rgba(PAINT.reference, -1), [68, 1, 84, 170]);
  assert.deepEqual(rgba(PAINT.classes, 0), [0, 0, 0, 0], "ocean is clear");
  assert.deepEqual(rgba(PAINT.classes, 3), [200, 30, 30, 130], "no-go zones red");
  assert.deepEqual(rgba(PAINT.classes, 4), [0, 0, 0, 0], "no data is clear");
  assert.deepEqual(rgba(PAINT.segments, -1), [15, 23, 42, 90]);
  assert.deepEqual(rgba(PAINT.segments, 7), rgba(PAINT.segments, 1), "the palette repeats");
});

test("a grid is painted north up, row by row", () => {
  // 2 × 2, south row first: the south-west cell ends in the image's bottom-left pixel.
  const px = new Uint8ClampedArray(16);
  paintGrid([3, 0, 1, 2], 2, 2, PAINT.classes, px);
  assert.deepEqual([...px.slice(8, 12)], [200, 30, 30, 130], "south-west (no-go) at the bottom left");
  assert.deepEqual([...px.slice(12, 16)], [0, 0, 0, 0], "south-east (ocean) clear");
  assert.deepEqual([...px.slice(0, 4)], [240, 170, 60, 120], "north-west (shallow) at the top left");
  assert.deepEqual([...px.slice(4, 8)], [120, 100, 70, 90], "north-east (land)");
});

test("isobaths of a cone lie on its circles", () => {
  const n = 41, c = 20;
  const values = Float32Array.from({ length: n * n }, (_, k) => Math.hypot((k % n) - c, Math.floor(k / n) - c));
  const levels = [5, 12.5, 18];
  const out = contourLevels(values, n, n, levels);
  assert.deepEqual(out.map(([z]) => z), levels);
  for (const [z, segs] of out) {
    // A circle of radius r crosses about 8r cells of a unit grid (its length times the mean
    // of |cos| + |sin|, 4/π), each giving one segment.
    assert.ok(segs.length >= 7 * z && segs.length <= 9 * z, `level ${z}: ${segs.length} segments`);
    for (const seg of segs) {
      assert.equal(seg.length, 2);
      for (const [i, j] of seg) {
        // Linear interpolation along a cell edge of a cone is off its circle by less than
        // the cone's curvature over one cell: 1 / (2 r).
        assert.ok(Math.abs(Math.hypot(i - c, j - c) - z) < 1 / z, `level ${z}: (${i}, ${j})`);
      }
    }
  }
  // One level at a time gives the same segments in the same order.
  for (const [k, z] of levels.entries()) assert.deepEqual(contourLevels(values, n, n, [z])[0], out[k]);
});

test("cells touching missing data give no isobath, and a saddle gives two segments", () => {
  const ramp = [0, 10, 0, 10, 0, 10];
  assert.equal(contourLevels(ramp, 2, 3, [5])[0][1].length, 2, "one segment per cell");
  assert.equal(contourLevels([0, 10, 0, 10, null, 10], 2, 3, [5])[0][1].length, 1, "null is missing");
  assert.equal(contourLevels([0, 10, NaN, 10, 0, NaN], 2, 3, [5])[0][1].length, 0);
  // Corners 0, 10, 0, 10 anticlockwise: two diagonal corners above the level.
  const saddle = contourLevels([0, 10, 10, 0], 2, 2, [5])[0][1];
  assert.deepEqual(saddle, [[[0.5, 0], [1, 0.5]], [[0.5, 1], [0, 0.5]]]);
  assert.deepEqual(contourLevels([7, 7, 7, 7], 2, 2, [7, 8])[0][1], [], "a flat cell at the level has no crossing");
});

test("the legend's swatches are the colours the map shows, shallow water unlike land", () => {
  const rgb = (/** @type {string} */ css) => css.match(/\d+/g)?.map(Number) ?? [];
  // What a canvas shows for a tint of alpha a over an opaque pixel: a·tint + (1 − a)·under.
  const shown = (/** @type {number[]} */ under, /** @type {number[]} */ tint) => under.slice(0, 3).map((u, k) => Math.round((tint[3] / 255) * tint[k] + (1 - tint[3] / 255) * u));
  const legend = legendColours();
  assert.deepEqual(rgb(legend.shallow), shown(rgba(PAINT.relief, 10), rgba(PAINT.classes, 1)));
  assert.deepEqual(rgb(legend.land), shown(rgba(PAINT.relief, -50), rgba(PAINT.classes, 2)));
  const distance = (/** @type {number[]} */ a, /** @type {number[]} */ b) => Math.hypot(...a.map((x, k) => x - b[k]));
  assert.ok(distance(rgb(legend.shallow), rgb(legend.land)) > 40, `${legend.shallow} and ${legend.land} look alike`);
  assert.ok(legend.deep.startsWith("linear-gradient(90deg, rgb(214, 240, 246) 0%") && legend.deep.endsWith("rgb(30, 50, 110) 100%)"), legend.deep);
});

test("the nearest grid node: rounded to the closer node, -1 more than half a step outside", () => {
  // 4 × 3 nodes, 0.25° apart from 10°E, 40°N: index j·4 + i.
  const g = { lon: { start: 10, step: 0.25, len: 4 }, lat: { start: 40, step: 0.25, len: 3 } };
  assert.equal(nearestNode(g, 10, 40), 0);
  assert.equal(nearestNode(g, 10.76, 40.37), 1 * 4 + 3, "the east end of the middle row");
  assert.equal(nearestNode(g, 10.12, 40.13), 1 * 4 + 0, "0.13 of a 0.25 step rounds up, 0.12 down");
  assert.equal(nearestNode(g, 9.876, 40), 0, "within half a step west of the first node");
  assert.equal(nearestNode(g, 9.874, 40), -1, "more than half a step west");
  assert.equal(nearestNode(g, 10.5, 40.626), -1, "more than half a step north of the last row");
  assert.equal(nearestNode(g, NaN, 40), -1);
});

test("a segment's shading is unlike every mask's, and unlike the next segment's, over the ocean", () => {
  const under = rgba(PAINT.relief, 100);
  // What a canvas shows for a tint of alpha a over an opaque pixel: a·tint + (1 − a)·under.
  const over = (/** @type {number[]} */ t) => under.slice(0, 3).map((u, k) => (t[3] / 255) * t[k] + (1 - t[3] / 255) * u);
  const distance = (/** @type {number[]} */ a, /** @type {number[]} */ b) => Math.hypot(...a.map((x, k) => x - b[k]));
  const masks = [1, 2, 3].map((c) => over(rgba(PAINT.classes, c)));
  const segments = [0, 1, 2, 3, 4, 5].map((k) => over(rgba(PAINT.segments, k)));
  segments.forEach((s, k) => {
    for (const [c, m] of masks.entries()) assert.ok(distance(s, m) >= 45, `segment ${k} looks like mask class ${c + 1}: ${distance(s, m)}`);
    assert.ok(distance(s, segments[(k + 1) % 6]) >= 45, `segments ${k} and ${(k + 1) % 6} look alike`);
  });
});
