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
shopt -s nullglob
plys=("$scans"/*.ply)
if [ ${#plys[@]} -eq 0 ]; then
  echo "SKIP: no shared scans in $scans"; exit 77
fi
. "$here/npm_package.sh"
need_npm_package "$prefix" "$package" laz-perf/package.json
rm -rf "$work" && mkdir -p "$work" || exit 1
"$tool" "$work" "${plys[@]}" || exit 1
node "$here/compare_laz_perf.mjs" "$prefix/node_modules" "$work"
