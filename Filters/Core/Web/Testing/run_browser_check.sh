#!/usr/bin/env bash
# The browser check (ctest label "browser"): every glb of <folder> loaded by three.js in headless
# Chromium from a server on 127.0.0.1, no console error, a screenshot that is not blank.
# Exit 77 (ctest SKIP) when chromium, node or the npm packages are missing, with the reason.
# --tileset: walk <folder>/tileset.json (a district) and print the time to the root's first frame.
#   run_browser_check.sh <npm prefix> <folder> <screenshot.png> [--tileset] [producer args...]
set -u
prefix="$1" folder="$2" shot="$3"
shift 3
mode=""
if [ "${1:-}" = "--tileset" ]; then mode=tileset; shift; fi
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
chromium="$(command -v chromium || command -v chromium-browser || true)"
if [ -z "$chromium" ]; then
  echo "SKIP: chromium is not installed (apt install chromium; scripts/setup.sh does)"; exit 77
fi
bash "$here/npm_web_install.sh" "$prefix" || exit $?
if [ $# -gt 0 ]; then
  rm -rf "$folder" && mkdir -p "$folder" || exit 1
  "$@" "$folder" || { echo "FAIL: the producer '$*' failed"; exit 1; }
fi
mkdir -p "$(dirname "$shot")"
node "$here/browser/browser_check.mjs" "$prefix/node_modules" "$folder" "$chromium" "$shot" $mode
