// The generator parameter form's pure half: labels with units, the leaves a form shows,
// and reading values back into the preset's shape with a wrong entry refused by name.
import { test } from "node:test";
import assert from "node:assert/strict";
import { collect, labelOf, leaves } from "../../web/app/paramform.js";

test("labels carry the unit the name ends with", () => {
  assert.equal(labelOf("center.lon_deg"), "center › lon (°)");
  assert.equal(labelOf("drift_u_mps"), "drift u (m/s)");
  assert.equal(labelOf("vertical_gradient_per_m"), "vertical gradient (/m)");
  assert.equal(labelOf("turn_deg_per_h"), "turn (°/h)");
  assert.equal(labelOf("sigma_floor"), "sigma floor");
});

const preset = { generator: "gaussian_eddy", center: { lon_deg: -87.5, lat_deg: 29.5 }, radius_m: 25000, anticlockwise: false, depth_efold_m: null };

test("every number, flag and null is a field; the tag is not; descriptions follow $ref", () => {
  const schema = {
    properties: { center: { $ref: "#/definitions/GeoPoint", description: "Centre" }, radius_m: { description: "Radius" } },
    definitions: { GeoPoint: { properties: { lon_deg: { description: "Longitude" } } } },
  };
  assert.deepEqual(leaves(preset, schema), [
    ["center.lon_deg", -87.5, "Longitude"],
    ["center.lat_deg", 29.5, ""],
    ["radius_m", 25000, "Radius"],
    ["anticlockwise", false, ""],
    ["depth_efold_m", null, ""],
  ]);
});

test("values come back in the preset's shape, and a wrong one is refused by its label", () => {
  /** @type {Record<string, string | boolean>} */
  const typed = { "center.lon_deg": "-87.25", "center.lat_deg": "29.5", radius_m: " 30000 ", anticlockwise: true, depth_efold_m: "" };
  assert.deepEqual(collect(preset, (p) => typed[p]), {
    generator: "gaussian_eddy", center: { lon_deg: -87.25, lat_deg: 29.5 }, radius_m: 30000, anticlockwise: true, depth_efold_m: null,
  });
  assert.throws(() => collect(preset, (p) => (p === "radius_m" ? "25 km" : typed[p])), /radius \(m\) must be a number, not “25 km”/);
  assert.throws(() => collect(preset, (p) => (p === "center.lat_deg" ? "" : typed[p])), /center › lat \(°\) must be a number/);
});
