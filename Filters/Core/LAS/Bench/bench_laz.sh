#!/usr/bin/env bash
# LAZ decode throughput: our reader (um_las_bench read / stream) against laz-perf under node
# (lazperf_decode.mjs), on the same files, in the same run, alternating so that both see the
# same machine load. Writes a markdown table to stdout (and to $OUT if set).
#   bench_laz.sh <build dir> [scan.ply] [points] [repeats]
# The files: the scan (default the largest AHN3 tile of the shared data) with synthetic
# attributes as um_laz_interop_files makes them, tiled to `points` (default 3,000,000) by
# um_las_bench replicate, as LAZ point formats 0, 3 and 7 (chunks of 50,000). laz-perf is installed
# into <build dir>/npm-laz if missing (as the um_laz_perf test does).
set -euo pipefail
build="$1"
scan="${2:-/work/shared/data/city3d/ahn3_02533.ply}"
points="${3:-3000000}"
repeats="${4:-5}"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="$build/bin"
prefix="$build/npm-laz"
work="$(mktemp -d "${TMPDIR:-/tmp}/um_laz_bench.XXXXXX")"
trap 'rm -rf "$work"' EXIT
if [ ! -f "$prefix/node_modules/laz-perf/package.json" ]; then
  npm install --prefix "$prefix" --no-audit --no-fund laz-perf@0.0.7 >/dev/null
fi
"$bin/um_laz_interop_files" "$work/src" "$scan" >/dev/null
name="$(basename "$scan" .ply)"
rows=()
for f in 0 3 7; do
  file="$work/bench_f$f.laz"
  "$bin/um_las_bench" replicate "$work/src/${name}_f$f.las" "$file" "$points" >/dev/null
  size=$(stat -c %s "$file")
  ours_read=$("$bin/um_las_bench" read "$file" "$repeats")
  theirs=$(node "$here/lazperf_decode.mjs" "$prefix/node_modules" "$file" "$repeats")
  ours_stream=$("$bin/um_las_bench" stream "$file" "$repeats")
  pick() { sed -E "s/.*wall median ([0-9.]+) \(best ([0-9.]+)\), CPU median ([0-9.]+).*/\1 | \2 | \3/" <<<"$1"; }
  rows+=("| $f | $points | $((size / 1000)) kB | um_las readLas | $(pick "$ours_read") |")
  rows+=("| $f | $points | $((size / 1000)) kB | um_las streamLas | $(pick "$ours_stream") |")
  rows+=("| $f | $points | $((size / 1000)) kB | laz-perf (node) | $(pick "$theirs") |")
done
{
  echo "| format | points | LAZ size | decoder | wall median M pts/s | wall best | CPU median M pts/s |"
  echo "|---|---|---|---|---|---|---|"
  printf '%s\n' "${rows[@]}"
  echo
  echo "$(date -u +%Y-%m-%dT%H:%MZ), $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg); node $(node --version);"
  echo "command: Filters/Core/LAS/Bench/bench_laz.sh $build $scan $points $repeats"
} | tee ${OUT:+"$OUT"}
