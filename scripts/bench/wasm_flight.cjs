// Times both flight models in wasm under node (performance.now()), the same workload as
// `glider-range bench-flight` (median of 7 differential calls of N runs). Usage: node wasm_flight.cjs PKG_DIR INPUT.csv PARAMS.json [N]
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
  // Each call parses once and writes the last output's CSV once; timing a call of n runs
  // against a call of one run leaves the n − 1 model runs alone, as the native bench times.
  const samples = [];
  let digest = "";
  for (let round = 0; round < 7; round++) {
    const t0 = performance.now();
    digest = pkg.flight_bench(model, input, params, n);
    const t1 = performance.now();
    pkg.flight_bench(model, input, params, 1);
    samples.push(((t1 - t0) - (performance.now() - t1)) / (n - 1));
  }
  samples.sort((a, b) => a - b);
  const median = samples[3];
  console.log(JSON.stringify({ workload: `flight_${model}`, rows, runs: n, median_ms: median, us_per_sample: (median * 1000) / rows, digest }));
}
