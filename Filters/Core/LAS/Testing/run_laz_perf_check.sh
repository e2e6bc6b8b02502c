#!/usr/bin/env bash
# The laz-perf comparison (ctest um_laz_perf): installs the pinned npm package into the build
# folder on first use, writes LAS/LAZ pairs of formats 0-3 from every shared scan and from a
# synthetic cloud, and lets node check that laz-perf decodes each .laz to the .las records.
# Exit 77 (ctest SKIP) when node/npm or the package cannot be had, with the reason.
#   run_laz_perf_check.sh <um_laz_interop_files> <npm prefix> <work dir> <dir of scans .ply>
set -u
tool="$1" prefix="$2" work="$3" scans="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
package="laz-perf@0.0.7"
if ! command -v node >/dev/null; then
  echo "SKIP: node is not installed (the comparison needs Node 18+)"; exit 77
fi
shopt -s nullglob
plys=("$scans"/*.ply)
if [ ${#plys[@]} -eq 0 ]; then
  echo "SKIP: no shared scans in $scans"; exit 77
fi
if [ ! -f "$prefix/node_modules/laz-perf/package.json" ]; then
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
"$tool" "$work" "${plys[@]}" || exit 1
node "$here/compare_laz_perf.mjs" "$prefix/node_modules" "$work"
