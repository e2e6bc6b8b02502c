#!/usr/bin/env bash
# Installs, builds and runs every test of a flavour under a virtual X server, then the robustness
# suite (Testing/Fuzz) in a second build with ASan + UBSan on our code.
#   scripts/test.sh [paraview|vtk]      (default: paraview, or $URBANMESH_FLAVOR)
# The robustness suite runs in the ParaView flavour by default; URBANMESH_FUZZ=1 runs it in the
# VTK flavour too, URBANMESH_FUZZ=0 skips it. Each ctest run prints its own summary line
# ("N% tests passed, N tests failed out of N"); .ci/run adds them up.
set -uo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
flavour="${1:-${URBANMESH_FLAVOR:-paraview}}"
flavour="$(echo "$flavour" | tr '[:upper:]' '[:lower:]')"
build="$(bash "$here/scripts/setup.sh" "$@" | tail -n 1)" || exit 1
jobs="$(nproc 2>/dev/null || echo 2)"
status=0
cd "$build"
# -noreset: by default Xvfb resets when its last client disconnects and drops any client that
# connects meanwhile, which made a parallel render test abort with "bad X server connection".
xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure -j "$jobs" || status=1

fuzz="${URBANMESH_FUZZ:-}"
[ -n "$fuzz" ] || { [ "$flavour" = paraview ] && fuzz=1 || fuzz=0; }
if [ "$fuzz" = 1 ]; then
  echo "=== robustness suite (ASan + UBSan build of UrbanMesh's code) ==="
  start=$(date +%s)
  san="$here/build-$flavour-sanitize"
  case "$flavour" in paraview) cmake_flavour=ParaView ;; *) cmake_flavour=VTK ;; esac
  # -O1 -g1: fast enough to compile and to run, with file:line in the reports; Debug keeps the
  # asserts. Only the fuzz drivers and what they link are built.
  if cmake -S "$here" -B "$san" -DURBANMESH_FLAVOR="$cmake_flavour" -DURBANMESH_SANITIZE=ON \
       -DCMAKE_BUILD_TYPE=Debug "-DCMAKE_CXX_FLAGS_DEBUG=-O1 -g1" -DCMAKE_C_FLAGS_DEBUG=-O1 >/dev/null &&
     cmake --build "$san" -j "$jobs" --target um_fuzz_cores urbanmesh >/dev/null; then
    built=$(date +%s)
    echo "robustness suite: sanitizer build took $((built - start)) s"
    (cd "$san" && ctest -L fuzz --output-on-failure -j 2) || status=1
    echo "robustness suite: run took $(($(date +%s) - built)) s"
  else
    echo "robustness suite: the sanitizer build failed"
    echo "0% tests passed, 2 tests failed out of 2" # fuzz.cores and fuzz.cli did not run
    status=1
  fi
fi
exit $status
