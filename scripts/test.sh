#!/usr/bin/env bash
# Installs, builds and runs every test of a flavour under a virtual X server.
#   scripts/test.sh [paraview|vtk]      (default: paraview, or $URBANMESH_FLAVOR)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(bash "$here/scripts/setup.sh" "$@" | tail -n 1)"
cd "$build"
# ctest's summary ("100% tests passed, 0 tests failed out of N") is the last thing printed.
# -noreset: by default Xvfb resets when its last client disconnects and drops any client that
# connects meanwhile, which made a parallel render test abort with "bad X server connection".
xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
