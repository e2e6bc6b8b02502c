#!/usr/bin/env bash
# The @loaders.gl/las comparison (ctest um_las_loaders_gl): installs the pinned npm package into
# the build folder on first use, writes LAS 1.2 files of formats 0-3 from a shared scan and lets
# node compare. Exit 77 (ctest SKIP) when node/npm or the package cannot be had, with the reason.
#   run_loaders_gl_check.sh <um_las_interop_files> <scan.ply> <npm prefix> <work dir>
set -u
tool="$1" scan="$2" prefix="$3" work="$4"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
package="@loaders.gl/las@4.5.1"
if [ ! -f "$scan" ]; then
  echo "SKIP: the shared scan $scan is missing"; exit 77
fi
. "$here/npm_package.sh"
need_npm_package "$prefix" "$package" @loaders.gl/las
rm -rf "$work" && mkdir -p "$work" || exit 1
"$tool" "$scan" "$work" || exit 1
node "$here/compare_loaders_gl.mjs" "$prefix/node_modules" "$work"
