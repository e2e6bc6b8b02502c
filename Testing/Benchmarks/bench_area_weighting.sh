#!/usr/bin/env bash
# Benchmark (not a test): Area Weighting 1 (pure area, Garland-Heckbert) against the default 0.5
# on Poisson reconstructions of the shared scans other than the benchmark meshes: plain QEM
# (--penalty none) to 10% and 3% of the faces, distance of the reconstruction's vertices to the
# decimated mesh (urbanmesh compare, reference -> compared), and the ratio 0.5 / 1.
#   bash Testing/Benchmarks/bench_area_weighting.sh [build dir] [work dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$here/build-vtk}"
work="${2:-/tmp/urbanmesh-bench/area-weighting}"
data="$here/../shared/data/city3d"
um="$build/bin/urbanmesh"
[ -x "$um" ] || { echo "bench_area_weighting.sh: no urbanmesh in $build/bin" >&2; exit 2; }
mkdir -p "$work"
# mean, max (reference -> compared) and the reference's face count, from one compare run
stats() {
  "$um" compare "$1" "$2" 2>&1 | awk '/^faces:/ {f = $3; gsub(/,/, "", f)}
    /reference -> compared/ {m = $5; x = $7} END {print m, x, f}'
}
printf '%-16s %5s %8s %5s %9s %9s %6s %7s %7s\n' scan depth faces "keep" "mean(1)" "mean(.5)" \
  ratio "max(1)" "max(.5)"
for spec in ahn3_00303:9 ahn3_00717:9 dales3d_00017:10 dales3d_00052:10 vaihingen_00000:9; do
  name="${spec%%:*}"; depth="${spec##*:}"
  mesh="$work/$name.ply"
  "$um" reconstruct "$data/$name.ply" -o "$mesh" --depth "$depth" --trim 1.0 -q >/dev/null
  for target in 0.9 0.97; do
    for w in 1 0.5; do
      "$um" decimate "$mesh" -o "$work/${name}_${target}_$w.ply" --penalty none --cost gh \
        --reduction "$target" --area-weighting "$w" -q >/dev/null
    done
    read -r m1 x1 faces <<<"$(stats "$mesh" "$work/${name}_${target}_1.ply")"
    read -r m5 x5 _ <<<"$(stats "$mesh" "$work/${name}_${target}_0.5.ply")"
    keep="$(awk -v t="$target" 'BEGIN {printf "%d%%", (1 - t) * 100 + 0.5}')"
    ratio="$(awk -v a="$m5" -v b="$m1" 'BEGIN {printf "%.3f", a / b}')"
    printf '%-16s %5s %8s %5s %9s %9s %6s %7s %7s\n' "$name" "$depth" "$faces" "$keep" "$m1" \
      "$m5" "$ratio" "$x1" "$x5"
  done
done
