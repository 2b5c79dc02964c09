// A static file server for the page, with what python's http.server lacks: HTTP Range
// requests (206 Partial Content), which the page uses to read windows of a Cloud-Optimized
// GeoTIFF without downloading it, and HEAD. No server logic beyond serving files.
//   node scripts/static-server.mjs DIR [PORT]   (binds 127.0.0.1; prints the URL)
// Also imported by the browser tests: startStaticServer(dir, port) -> { server, url }.
import { createServer } from "node:http";
import { open, stat } from "node:fs/promises";
import { extname, join, normalize, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const types = {
  ".html": "text/html", ".js": "text/javascript", ".mjs": "text/javascript", ".css": "text/css",
  ".wasm": "application/wasm", ".json": "application/json", ".tif": "image/tiff", ".nc": "application/x-netcdf",
};

export function startStaticServer(dir, port = 0) {
  const root = resolve(dir);
  const server = createServer(async (req, res) => {
    let path = normalize(decodeURIComponent(new URL(req.url, "http://x").pathname)).replace(/^(\.\.[/\\])+/, "");
    if (path.endsWith("/")) path += "index.html";
    const file = join(root, path);
    let info;
    try {
      info = await stat(file);
      if (!info.isFile() || !file.startsWith(root)) throw new Error("not a file");
    } catch {
      res.writeHead(404).end();
      return;
    }
    const headers = { "content-type": types[extname(file)] || "application/octet-stream", "accept-ranges": "bytes" };
    let start = 0, end = info.size - 1, status = 200;
    const range = /^bytes=(\d*)-(\d*)$/.exec(req.headers.range || "");
    if (req.headers.range && !range) {
      res.writeHead(416, { "content-range": `bytes */${info.size}` }).end();
      return;
    }
    if (range) {
      if (range[1] === "") { start = Math.max(0, info.size - Number(range[2])); } else {
        start = Number(range[1]);
        end = range[2] === "" ? info.size - 1 : Math.min(Number(range[2]), info.size - 1);
      }
      if (start > end || start >= info.size) {
        res.writeHead(416, { "content-range": `bytes */${info.size}` }).end();
        return;
      }
      status = 206;
      headers["content-range"] = `bytes ${start}-${end}/${info.size}`;
    }
    headers["content-length"] = String(end - start + 1);
    res.writeHead(status, headers);
    if (req.method === "HEAD" || info.size === 0) {
      res.end();
      return;
    }
    const fh = await open(file, "r");
    fh.createReadStream({ start, end }).on("close", () => fh.close()).pipe(res);
  });
  return new Promise((ok) => server.listen(port, "127.0.0.1", () => ok({ server, url: `http://127.0.0.1:${server.address().port}/` })));
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const [dir = "web", port = "8080"] = process.argv.slice(2);
  const { url } = await startStaticServer(dir, Number(port));
  console.log(`glider-range is served at ${url}`);
}
