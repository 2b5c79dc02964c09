// The page's entry point: starts the science worker and compiles its wasm here, at once,
// so the download and compilation overlap the worker's own scripts loading and the
// page's modules arriving (index.html preloads them all), then runs the composition root
// (main.js) with its client. The compiled module is handed to the worker.
import { SCIENCE_WASM, SCIENCE_WORKER, WorkerClient } from "./protocol.js";

performance.mark("boot");
const wasm = WebAssembly.compileStreaming(fetch(SCIENCE_WASM));
const client = new WorkerClient(SCIENCE_WORKER, { wasm });
const { main } = await import("./main.js");
main(client);
