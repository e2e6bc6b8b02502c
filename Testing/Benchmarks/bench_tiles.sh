#!/bin/bash
# Tiled pipeline benchmark (issue 17): a district of N points made from the shared scans
# (make_district.py, streamed), run through the tiled pipeline (um_tiles_pipeline: the driver of
# `urbanmesh pipeline --tile-size`, without VTK), its merged mesh checked by check_tiled_mesh.py
# (seam boundary edges, non-manifold edges, duplicate vertices, face budget), against one scan
# that fits in memory run through the same stages as a single tile. Prints figures; not a test.
#
#   bash Testing/Benchmarks/bench_tiles.sh BUILD_CORE_DIR [POINTS=1e7] [WORK=/tmp/urbanmesh-tiles-bench]
#   (BUILD_CORE_DIR: a build of Filters/Core, e.g. cmake -S Filters/Core -B build-core)
# Settings: tiles of 60 m, margin 6 m, depth 9, keep 10%, trim 1 m, 2 threads; the single scan
# (ahn3_02533.ply, 113 x 111 m) runs as one tile of 130 m at depth 10 (a cell of 0.15 m in both).
set -euo pipefail
BUILD=${1:?usage: bench_tiles.sh BUILD_CORE_DIR [POINTS] [WORK]}
POINTS=${2:-1e7}
WORK=${3:-/tmp/urbanmesh-tiles-bench}
HERE=$(cd "$(dirname "$0")" && pwd)
SHARED=${URBANMESH_SHARED:-$HERE/../../../shared}
EXE=$BUILD/Tiles/um_tiles_pipeline
mkdir -p "$WORK"
cd "$WORK"
district=district_${POINTS}.ply
[ -f "$district" ] || /usr/bin/python3 "$HERE/make_district.py" "$district" "$POINTS" --scans "$SHARED/data/city3d"
common=(--keep 0.1 --trim 1 --threads 2)

echo "== single scan in memory (one tile) =="
/usr/bin/time -v "$EXE" "$SHARED/data/city3d/ahn3_02533.ply" --tile-size 130 --tile-margin 5 --depth 10 \
  "${common[@]}" --merged single.ply > single.log 2> single.time
grep -E "^(points|faces|time|peak)" single.log
grep -E "Maximum resident|Elapsed" single.time

echo "== district, tiled =="
/usr/bin/time -v "$EXE" "$district" --tile-size 60 --tile-margin 6 --depth 9 \
  "${common[@]}" --merged district_merged.ply > district.log 2> district.time
grep -E "^(split|tiling|points|cell|faces|zip|time|peak)" district.log
grep -E "Maximum resident|Elapsed" district.time
read -r ox oy size nx ny < <(sed -n 's/^tiling: origin \([-0-9.]*\) \([-0-9.]*\) size \([0-9.]*\) margin [0-9.]* nx \([0-9]*\) ny \([0-9]*\)$/\1 \2 \3 \4 \5/p' district.log)
target=$(sed -n 's/.*target \([0-9]*\),.*/\1/p' district.log)
echo "== merged mesh check (exact seam planes, then within 1 cm) =="
/usr/bin/python3 "$HERE/check_tiled_mesh.py" district_merged.ply --origin "$ox" "$oy" --size "$size" \
  --nx "$nx" --ny "$ny" --expect-faces "$target" || true
/usr/bin/python3 "$HERE/check_tiled_mesh.py" district_merged.ply --origin "$ox" "$oy" --size "$size" \
  --nx "$nx" --ny "$ny" --tol 0.01 | head -1
