// Times the 54-mission benchmark in wasm under node (performance.now()), episodes parsed
// beforehand, and checks the fingerprints against the golden list.
// Usage: node wasm_benchmark.cjs PKG_DIR GOLDEN [ROUNDS]
const { performance } = require("node:perf_hooks");
const path = require("node:path");
const pkg = require(path.resolve(process.argv[2], "glider_web.js"));
const golden = require("node:fs").readFileSync(process.argv[3], "utf8");
const rounds = Number(process.argv[4] || 3);
const bench = new pkg.WebBenchmark();
const times = [];
let lines = "";
for (let i = 0; i < rounds; i++) {
  const t0 = performance.now();
  lines = bench.run();
  times.push(performance.now() - t0);
}
times.sort((a, b) => a - b);
console.log(JSON.stringify({ workload: "benchmark_54", rounds, median_ms: times[Math.floor(rounds / 2)], fingerprints_equal_golden: lines === golden }));
if (lines !== golden) process.exit(1);
