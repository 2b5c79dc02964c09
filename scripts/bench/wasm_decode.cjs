// The wasm side of the decode benchmark: the same `variable_stats` as
// `cargo bench -p glider_formats --bench decode`, in glider_web_files' wasm under node, reading
// the file through the range-reader path a Web Worker uses for a dropped File (here
// fs.readSync instead of FileReaderSync), timed with performance.now().
// usage: node wasm_decode.cjs PKG_DIR FILE VARIABLE [ROUNDS]
const fs = require("fs");
const path = require("path");
const { performance } = require("perf_hooks");
const [pkg, file, variable, roundsArg] = process.argv.slice(2);
const web = require(path.resolve(pkg, "glider_web_files.js"));
const fd = fs.openSync(file, "r");
const size = fs.fstatSync(fd).size;
let fetched = 0;
const read = (offset, length) => {
  const buf = Buffer.allocUnsafe(length);
  fs.readSync(fd, buf, 0, length, offset);
  fetched += length;
  return buf;
};
const rounds = Number(roundsArg || 1);
const nc = web.WebNetCdf.openRange(path.basename(file), size, read, 2 ** 34);
for (let round = 1; round <= rounds; round++) {
  fetched = 0;
  const t0 = performance.now();
  const stats = JSON.parse(nc.stats(variable));
  const seconds = (performance.now() - t0) / 1000;
  const values = stats.shape.reduce((a, b) => a * b, 1);
  console.log(JSON.stringify({
    round, reader: "wasm (node " + process.version + ")", kind: "full", values, valid: stats.valid,
    mean: stats.mean.toExponential(9), seconds: Number(seconds.toFixed(4)),
    mb_per_s: Number((values * 4 / seconds / 1e6).toFixed(1)), bytes_fetched: fetched,
  }));
}
