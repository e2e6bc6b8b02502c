#!/usr/bin/env bash
# Installs the pinned npm packages of the web checks into <prefix> (once). Exit 77 (ctest SKIP)
# with the reason when node/npm or the packages cannot be had.
#   npm_web_install.sh <prefix>
set -u
prefix="$1"
packages=(gltf-validator@2.0.0-dev.3.10 draco3dgltf@1.5.9 three@0.187.0)
if ! command -v node >/dev/null; then
  echo "SKIP: node is not installed (the checks need Node 18+)"; exit 77
fi
for p in gltf-validator draco3dgltf three; do
  [ -d "$prefix/node_modules/$p" ] || missing=1
done
if [ -n "${missing:-}" ]; then
  if ! command -v npm >/dev/null; then
    echo "SKIP: npm is not installed, cannot install ${packages[*]}"; exit 77
  fi
  mkdir -p "$prefix"
  # flock: the node and browser tests may install at the same time.
  if ! flock "$prefix" timeout 300 npm install --prefix "$prefix" --no-audit --no-fund "${packages[@]}" >"$prefix/npm.log" 2>&1; then
    echo "SKIP: 'npm install ${packages[*]}' failed (offline?); see $prefix/npm.log:"
    tail -3 "$prefix/npm.log"; exit 77
  fi
  # The official 3D Tiles validator when the registry has it (the node check falls back to its
  # own schema check otherwise and says so).
  flock "$prefix" timeout 300 npm install --prefix "$prefix" --no-audit --no-fund 3d-tiles-validator \
    >"$prefix/npm-3dtiles.log" 2>&1 || echo "note: 3d-tiles-validator could not be installed (see $prefix/npm-3dtiles.log)"
fi
exit 0
