// Times the reference mission in wasm under node (performance.now()), the same workload
// as the native criterion bench `reference_mission`. Usage: node wasm_mission.cjs PKG_DIR [N]
const { performance } = require("node:perf_hooks");
const pkg = require(require("node:path").resolve(process.argv[2], "glider_web.js"));
const n = Number(process.argv[3] || 200);
const episode = pkg.WebEpisode.builtin();
const fingerprint = episode.bench_reference_mission(5); // warm-up
const samples = [];
for (let i = 0; i < n; i++) {
  const t0 = performance.now();
  episode.bench_reference_mission(1);
  samples.push(performance.now() - t0);
}
samples.sort((a, b) => a - b);
const median = samples[Math.floor(n / 2)];
const mean = samples.reduce((a, b) => a + b, 0) / n;
console.log(JSON.stringify({ workload: "reference_mission", runs: n, median_ms: median, mean_ms: mean, fingerprint }));
