#!/usr/bin/env bash
# Sets up, builds the page with the embedded default episode, and serves it on
# 127.0.0.1 (PORT, default 8080). Prints the URL; Ctrl-C stops the server.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/setup.sh
./scripts/build-web.sh
port="${PORT:-8080}"
# Node's server, not python's http.server: the page reads COG windows by HTTP Range.
exec node scripts/static-server.mjs web/dist "$port"
