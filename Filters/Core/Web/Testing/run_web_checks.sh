#!/usr/bin/env bash
# The node checks of our glb files and tilesets (ctest um_web_node, cli.export.node): the npm
# packages (npm_web_install.sh), optionally <producer...> <folder> to write the files first, then
# check_web_files.mjs. Exit 77 (ctest SKIP) without node/npm/packages.
#   run_web_checks.sh <npm prefix> <folder> [producer args...]
set -u
prefix="$1" folder="$2"
shift 2
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bash "$here/npm_web_install.sh" "$prefix" || exit $?
if [ $# -gt 0 ]; then
  rm -rf "$folder" && mkdir -p "$folder" || exit 1
  "$@" "$folder" || { echo "FAIL: the producer '$*' failed"; exit 1; }
fi
node "$here/check_web_files.mjs" "$prefix/node_modules" "$folder"
