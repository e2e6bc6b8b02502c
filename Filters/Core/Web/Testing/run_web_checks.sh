#!/usr/bin/env bash
# The node checks of our glb files and tilesets (ctest um_web_node, cli.export.node): installs
# the pinned npm packages into <npm prefix> on first use, optionally runs <producer> <folder>
# to write the files, then check_web_files.mjs. Exit 77 (ctest SKIP) without node/npm or when
# the packages cannot be had, with the reason.
#   run_web_checks.sh <npm prefix> <folder> [producer args...]
set -u
prefix="$1" folder="$2"
shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
packages=(gltf-validator@2.0.0-dev.3.10 draco3dgltf@1.5.9 three@0.187.0)
if ! command -v node >/dev/null; then
  echo "SKIP: node is not installed (the checks need Node 18+)"; exit 77
fi
if [ ! -d "$prefix/node_modules/gltf-validator" ] || [ ! -d "$prefix/node_modules/draco3dgltf" ] \
   || [ ! -d "$prefix/node_modules/three" ]; then
  if ! command -v npm >/dev/null; then
    echo "SKIP: npm is not installed, cannot install ${packages[*]}"; exit 77
  fi
  mkdir -p "$prefix"
  if ! timeout 300 npm install --prefix "$prefix" --no-audit --no-fund "${packages[@]}" >"$prefix/npm.log" 2>&1; then
    echo "SKIP: 'npm install ${packages[*]}' failed (offline?); see $prefix/npm.log:"
    tail -3 "$prefix/npm.log"; exit 77
  fi
  # The official 3D Tiles validator, when the registry has it (the check falls back to its own
  # schema check otherwise and says so).
  timeout 300 npm install --prefix "$prefix" --no-audit --no-fund 3d-tiles-validator \
    >"$prefix/npm-3dtiles.log" 2>&1 || echo "note: 3d-tiles-validator could not be installed (see $prefix/npm-3dtiles.log)"
fi
if [ $# -gt 0 ]; then
  rm -rf "$folder" && mkdir -p "$folder" || exit 1
  "$@" "$folder" || { echo "FAIL: the producer '$*' failed"; exit 1; }
fi
node "$here/check_web_files.mjs" "$prefix/node_modules" "$folder"
