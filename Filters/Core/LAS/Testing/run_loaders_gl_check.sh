#!/usr/bin/env bash
# The @loaders.gl/las comparison (ctest um_las_loaders_gl): installs the pinned npm package into
# the build folder on first use, writes LAS 1.2 files of formats 0-3 from a shared scan and lets
# node compare. Exit 77 (ctest SKIP) when node/npm or the package cannot be had, with the reason.
#   run_loaders_gl_check.sh <um_las_interop_files> <scan.ply> <npm prefix> <work dir>
set -u
tool="$1" scan="$2" prefix="$3" work="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
package="@loaders.gl/las@4.5.1"
if ! command -v node >/dev/null; then
  echo "SKIP: node is not installed (the comparison needs Node 18+)"; exit 77
fi
if [ ! -f "$scan" ]; then
  echo "SKIP: the shared scan $scan is missing"; exit 77
fi
if [ ! -d "$prefix/node_modules/@loaders.gl/las" ]; then
  if ! command -v npm >/dev/null; then
    echo "SKIP: npm is not installed, cannot install $package"; exit 77
  fi
  mkdir -p "$prefix"
  if ! timeout 300 npm install --prefix "$prefix" --no-audit --no-fund "$package" >"$prefix/npm.log" 2>&1; then
    echo "SKIP: 'npm install $package' failed (offline?); see $prefix/npm.log:"
    tail -3 "$prefix/npm.log"; exit 77
  fi
fi
rm -rf "$work" && mkdir -p "$work" || exit 1
"$tool" "$scan" "$work" || exit 1
node "$here/compare_loaders_gl.mjs" "$prefix/node_modules" "$work"
