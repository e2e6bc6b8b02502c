#!/usr/bin/env bash
# Installs and builds (ParaView flavour by default), then runs the whole pipeline:
#   scripts/pipeline.sh [IN] [urbanmesh pipeline options...]
# With no input it runs on the built-in synthetic building scan and says where it wrote.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(bash "$here/scripts/setup.sh" "${URBANMESH_FLAVOR:-paraview}" | tail -n 1)"
exec "$build/bin/urbanmesh" pipeline "$@"
