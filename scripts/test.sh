#!/usr/bin/env bash
# Installs, builds and runs every test of a flavour under a virtual X server.
#   scripts/test.sh [paraview|vtk]      (default: paraview, or $URBANMESH_FLAVOR)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(bash "$here/scripts/setup.sh" "$@" | tail -n 1)"
cd "$build"
# ctest's summary ("100% tests passed, 0 tests failed out of N") is the last thing printed.
xvfb-run -a -s "-screen 0 1280x1024x24" ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)"
