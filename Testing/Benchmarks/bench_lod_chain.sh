#!/bin/sh
# Benchmark (not a test): a level-of-detail chain from one decimation run (um::decimateChain,
# levels 0.1 0.03 0.01) against one um::decimate() to the smallest level, on the d11 and d10
# Poisson meshes of ahn3_02533, timed alternately REPEAT times (median); then the mean/max
# distance of each chain level and of an independent decimate() to the same target
# (um_decimate_chain_bench). Then the same through the tool, one run each: `urbanmesh lod` with
# and without its distances, and `urbanmesh decimate --keep 0.01` (the stage tables).
#
#   sh Testing/Benchmarks/bench_lod_chain.sh BUILD_DIR [REPEAT] > results.md
#
# Everything runs under `nice`; the machine is shared (2 cores): read the ratios within a run.
set -eu
build=${1:?usage: bench_lod_chain.sh BUILD_DIR [REPEAT]}
repeat=${2:-3}
data=${URBANMESH_SHARED:-/work/shared}/data/meshes
tmp=${TMPDIR:-/tmp}/urbanmesh-bench-lod
mkdir -p "$tmp"
echo "# um::decimateChain (3 levels) vs one decimate() to 1%"
echo
echo "\`sh Testing/Benchmarks/bench_lod_chain.sh $build $repeat\`, $(date -u '+%Y-%m-%d %H:%M UTC'),"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg) (2 cores shared with other jobs)."
for mesh in ahn3_02533_poisson_d11 ahn3_02533_poisson_d10; do
  echo
  echo "## $mesh: core"
  echo
  nice "$build/bin/um_decimate_chain_bench" "$data/$mesh.ply" --repeat "$repeat"
  echo
  echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
  echo
  echo "## $mesh: urbanmesh (read, decimation with the filter's conversions, write; one run)"
  for run in "lod --levels 0.1,0.03,0.01 $tmp/$mesh" "lod --levels 0.1,0.03,0.01 --no-errors $tmp/${mesh}_noerr" \
      "decimate --keep 0.01 -o $tmp/${mesh}_1pct.ply"; do
    cmd=${run%% *}
    rest=${run#* }
    echo
    echo "\`urbanmesh $cmd $mesh.ply $rest -q\`"
    echo
    echo '```'
    # shellcheck disable=SC2086
    nice "$build/bin/urbanmesh" $cmd "$data/$mesh.ply" $rest -q | grep -v "feature penalty none"
    echo '```'
  done
done
