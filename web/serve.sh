#!/usr/bin/env bash
# Serves the playground on http://127.0.0.1:8000/ (or the port given; 0 picks a free one), each
# file precompressed when the browser accepts it (build it first with web/build.sh).
cd "$(dirname "$0")" && exec python3 serve.py "${1:-8000}"
