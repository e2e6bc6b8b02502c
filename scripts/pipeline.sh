#!/usr/bin/env bash
# Installs and builds (ParaView flavour by default), then runs the whole pipeline:
#   scripts/pipeline.sh [IN] [urbanmesh pipeline options...]
#   e.g. scripts/pipeline.sh scan.ply -o out.ply --depth 10 --keep 0.1   (keeps 10% of the faces)
# With no input it runs on the built-in synthetic building scan and says where it wrote.
# The face budget is one of --keep F (fraction kept), --reduction F (fraction removed, VTK's
# TargetReduction) or --faces N; `urbanmesh pipeline --help` lists every option.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(bash "$here/scripts/setup.sh" "${URBANMESH_FLAVOR:-paraview}" | tail -n 1)"
exec "$build/bin/urbanmesh" pipeline "$@"
