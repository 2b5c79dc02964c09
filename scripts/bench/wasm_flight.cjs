// Times both flight models in wasm under node (performance.now()), the same workload as
// `glider-range bench-flight` (median of 7 calls of N runs each). Usage: node wasm_flight.cjs PKG_DIR INPUT.csv PARAMS.json [N]
const { performance } = require("node:perf_hooks");
const fs = require("node:fs");
const path = require("node:path");
const pkg = require(path.resolve(process.argv[2], "glider_web.js"));
const input = fs.readFileSync(process.argv[3], "utf8");
const params = fs.readFileSync(process.argv[4], "utf8");
const n = Number(process.argv[5] || 50);
const rows = input.trim().split("\n").length - 1;
for (const model of ["steady", "dynamic"]) {
  pkg.flight_bench(model, input, params, 3); // warm-up
  // Parsing happens once per call, so each sample is one call of n runs, divided by n.
  const samples = [];
  let digest = "";
  for (let round = 0; round < 7; round++) {
    const t0 = performance.now();
    digest = pkg.flight_bench(model, input, params, n);
    samples.push((performance.now() - t0) / n);
  }
  samples.sort((a, b) => a - b);
  const median = samples[3];
  console.log(JSON.stringify({ workload: `flight_${model}`, rows, runs: n, median_ms: median, us_per_sample: (median * 1000) / rows, digest }));
}
