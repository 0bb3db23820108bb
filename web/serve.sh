#!/usr/bin/env bash
# Serves the playground on http://127.0.0.1:8000/ (build it first with web/build.sh).
cd "$(dirname "$0")" && exec python3 -m http.server --bind 127.0.0.1 "${1:-8000}"
