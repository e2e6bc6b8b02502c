#!/usr/bin/env bash
# Installs what a flavour needs (apt, idempotent), then configures and builds it.
#   scripts/setup.sh [paraview|vtk]      (default: paraview, or $URBANMESH_FLAVOR)
#   scripts/setup.sh format              only clang-format, for scripts/format.sh (no build)
# Builds into build-<flavour>/ at the top of the repository and prints its path last.
# ParaView's SDK and stock VTK 9.1 + PCL cannot be installed together on Debian 12
# (python3-paraview conflicts with python3-vtk9): choosing a flavour switches the machine.
set -euo pipefail
flavour="${1:-${URBANMESH_FLAVOR:-paraview}}"
flavour="$(echo "$flavour" | tr '[:upper:]' '[:lower:]')"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

common=(build-essential cmake libeigen3-dev libnanoflann-dev libgtest-dev xvfb xauth
        nlohmann-json3-dev libdraco-dev libproj-dev)
# The browser check of the web output (ctest label "browser") needs chromium; node/npm (Node 18+)
# are used by the interop tests when present (they install their npm packages themselves).
common+=(chromium)
case "$flavour" in
  paraview)
    want=("${common[@]}" paraview paraview-dev python3-paraview qtbase5-dev qttools5-dev
          libqt5svg5-dev libqt5opengl5-dev qtxmlpatterns5-dev-tools libqt5x11extras5-dev
          libopenmpi-dev libglew-dev)
    remove=(python3-vtk9 libvtk9-dev libpcl-dev libvtk9-qt-dev)
    cmake_flavour=ParaView ;;
  vtk)
    want=("${common[@]}" libvtk9-dev python3-vtk9 python3-numpy libpcl-dev libcgal-dev)
    remove=(python3-paraview)
    cmake_flavour=VTK ;;
  format)
    # scripts/format.sh only: neither the builds nor CI need it.
    want=(clang-format)
    remove=()
    cmake_flavour="" ;;
  *)
    echo "setup.sh: unknown flavour '$flavour' (paraview, vtk or format)" >&2; exit 2 ;;
esac

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }
missing=(); present=()
for p in "${want[@]}"; do installed "$p" || missing+=("$p"); done
for p in "${remove[@]}"; do installed "$p" && present+=("$p"); done
if ((${#missing[@]} || ${#present[@]})); then
  sudo=""; [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup.sh: apt: installing ${missing[*]:-nothing}; removing ${present[*]:-nothing}" >&2
  $sudo apt-get update -qq
  # apt does not resolve the ParaView/VTK conflict alone: the removals are named (pkg-).
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q \
    "${want[@]}" "${present[@]/%/-}" >&2
fi

if [ "$flavour" = format ]; then
  command -v clang-format
  exit 0
fi

build="$here/build-$flavour"
jobs="$(nproc 2>/dev/null || echo 2)"
cmake -S "$here" -B "$build" -DURBANMESH_FLAVOR="$cmake_flavour" -DCMAKE_BUILD_TYPE=Release >&2
cmake --build "$build" -j "$jobs" >&2
# The npm packages of the interop tests (um_las_loaders_gl, um_laz_perf), pinned, into the build
# folder where the tests look for them. The tests install them on first use as well and skip
# (ctest SKIP) without node, npm or network.
if command -v npm >/dev/null; then
  npm install --prefix "$build/npm-las" --no-audit --no-fund "@loaders.gl/las@4.5.1" >/dev/null 2>&1 ||
    echo "setup.sh: npm: @loaders.gl/las not installed (offline?); um_las_loaders_gl will skip" >&2
  npm install --prefix "$build/npm-laz" --no-audit --no-fund "laz-perf@0.0.7" >/dev/null 2>&1 ||
    echo "setup.sh: npm: laz-perf not installed (offline?); um_laz_perf will skip" >&2
fi
echo "$build"
