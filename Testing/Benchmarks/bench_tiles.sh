#!/bin/bash
# Tiled pipeline benchmark (issue 17): a district of N points made from the shared scans
# (make_district.py, streamed), run through the tiled pipeline (um_tiles_pipeline: the driver of
# `urbanmesh pipeline --tile-size`, without VTK), its merged mesh checked by check_tiled_mesh.py
# (seam boundary edges, non-manifold edges, duplicate vertices, face budget), against the scans
# the district is made of, each in memory as one tile, through the same stages. Prints CPU
# seconds (user + sys) per million points of both; not a test.
#
#   bash Testing/Benchmarks/bench_tiles.sh BUILD_DIR [POINTS=1e7] [WORK=/tmp/urbanmesh-tiles-bench]
#   (BUILD_DIR: a build of Filters/Core, e.g. cmake -S Filters/Core -B build-core, or the
#   project's build-paraview; the executable is looked for in Tiles/ and bin/)
# Settings: tiles of TILE_SIZE=136 m at TILE_DEPTH=10 (cube 144 m, cell 0.155 m) with the
# default margin (TILE_MARGIN=-1: 10% of the tile, at most 4 m), keep 10%, trim 1 m, 2 threads.
# The 2026-12-20 10M figures used TILE_SIZE=60 TILE_MARGIN=6 TILE_DEPTH=9. Each scan in memory
# is one tile of 130 m at depth 10 (a cell of 0.15 m).
set -euo pipefail
BUILD=${1:?usage: bench_tiles.sh BUILD_DIR [POINTS] [WORK]}
POINTS=${2:-1e7}
WORK=${3:-/tmp/urbanmesh-tiles-bench}
HERE=$(cd "$(dirname "$0")" && pwd)
SHARED=${URBANMESH_SHARED:-$HERE/../../../shared}
EXE=$BUILD/Tiles/um_tiles_pipeline
[ -x "$EXE" ] || EXE=$BUILD/bin/um_tiles_pipeline
EXE=$(cd "$(dirname "$EXE")" && pwd)/$(basename "$EXE")
TILE_SIZE=${TILE_SIZE:-136}
TILE_MARGIN=${TILE_MARGIN:--1}
TILE_DEPTH=${TILE_DEPTH:-10}
mkdir -p "$WORK"
cd "$WORK"
district=district_${POINTS}.ply
[ -f "$district" ] || /usr/bin/python3 "$HERE/make_district.py" "$district" "$POINTS" --scans "$SHARED/data/city3d"
common=(--keep 0.1 --trim 1 --threads 2)

cpu() { # user + sys seconds of a /usr/bin/time -v log
  awk -F': ' '/User time|System time/ {s += $2} END {printf "%.2f", s}' "$1"
}
echo "== the district's scans in memory (one tile each, one copy of each as the district mixes them) =="
ref_cpu=0
ref_points=0
for scan in ahn3_02533 dales3d_00017 dales3d_00052 ahn3_00303 ahn3_00717; do
  /usr/bin/time -v "$EXE" "$SHARED/data/city3d/$scan.ply" --tile-size 130 --tile-margin 5 --depth 10 \
    "${common[@]}" --merged "single_$scan.ply" > "single_$scan.log" 2> "single_$scan.time"
  n=$(sed -n 's/^points \([0-9]*\),.*/\1/p' "single_$scan.log")
  c=$(cpu "single_$scan.time")
  echo "$scan: $n points, $c CPU-s, $(grep -E "Maximum resident" "single_$scan.time" | sed 's/^[[:space:]]*//')"
  ref_cpu=$(echo "$ref_cpu + $c" | bc -l)
  ref_points=$((ref_points + n))
done
ref_rate=$(echo "$ref_cpu / $ref_points * 1000000" | bc -l)
printf "in memory: %.1f CPU-s per million points (%d points)\n" "$ref_rate" "$ref_points"

echo "== district, tiled =="
/usr/bin/time -v "$EXE" "$district" --tile-size "$TILE_SIZE" --tile-margin "$TILE_MARGIN" --depth "$TILE_DEPTH" \
  "${common[@]}" --merged district_merged.ply > district.log 2> district.time
grep -E "^(split|tiling|points|cell|faces|zip|time|peak)" district.log
grep -E "Maximum resident|Elapsed" district.time
tiled_points=$(sed -n 's/^points \([0-9]*\),.*/\1/p' district.log)
tiled_rate=$(echo "$(cpu district.time) / $tiled_points * 1000000" | bc -l)
printf "tiled: %.1f CPU-s per million points, %.2fx the scans in memory (goal: at most 1.2x)\n" \
  "$tiled_rate" "$(echo "$tiled_rate / $ref_rate" | bc -l)"
read -r ox oy size nx ny < <(sed -n 's/^tiling: origin \([-0-9.]*\) \([-0-9.]*\) size \([0-9.]*\) margin [0-9.]* nx \([0-9]*\) ny \([0-9]*\)$/\1 \2 \3 \4 \5/p' district.log)
target=$(sed -n 's/.*target \([0-9]*\),.*/\1/p' district.log)
echo "== merged mesh check (exact seam planes, then within 1 cm) =="
/usr/bin/python3 "$HERE/check_tiled_mesh.py" district_merged.ply --origin "$ox" "$oy" --size "$size" \
  --nx "$nx" --ny "$ny" --expect-faces "$target" || true
/usr/bin/python3 "$HERE/check_tiled_mesh.py" district_merged.ply --origin "$ox" "$oy" --size "$size" \
  --nx "$nx" --ny "$ny" --tol 0.01 | head -1
