#!/usr/bin/env bash
# The full LAS read path users get (benchmark, not a test), issue 19's goals "LAS at least 50M
# points/s from a warm file" and "peak memory proportional to the kept points":
#   Filters/Core/LAS/Bench/bench_las_read.sh <build> [scan.ply] [points] [tmpdir]
# Makes a LAS 1.2 format-1 file of <points> (default 20,000,000) points from the scan (synthetic
# classes 1, 2, 6 as um_las_interop_files gives them) in <tmpdir> (default /tmp/um_las_read;
# never the repository), then, each after a warm-up read of the file:
#  - the core: um_las_bench read (readLas into memory) and stream (nothing stored);
#  - vtkUrbanMeshLASReader::Update() under pvpython (vtkread.py), Recentre on (float32, what
#    ParaView shows) and off (absolute doubles, what the CLI reads), one process per class
#    setting, with its peak RSS (VmHWM);
#  - the CLI: `urbanmesh info` (the read stage of every command, plus the bounds) and
#    `urbanmesh convert x.las -o y.las [--classes]`, wall/user/system time and peak RSS.
set -euo pipefail
build=$(cd "${1:?build folder}" && pwd)
scan=${2:-/work/shared/data/city3d/ahn3_02533.ply}
points=${3:-20000000}
tmp=${4:-/tmp/um_las_read}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$tmp"
big="$tmp/big_f1.las"
if [ ! -f "$big" ]; then
  "$build/bin/um_las_interop_files" "$scan" "$tmp" > /dev/null
  "$build/bin/um_las_bench" replicate "$tmp/f1.las" "$big" "$points"
fi
echo "file: $big ($(stat -c %s "$big") bytes); $(date -u +%FT%RZ); load $(cut -d' ' -f1-3 /proc/loadavg)"
cat "$big" > /dev/null
echo "## core (um_las_bench, 5 reads, first not counted)"
for mode in read stream; do
  for c in "" 1 2; do
    "$build/bin/um_las_bench" $mode "$big" 5 $c | sed "s/^/$mode classes=${c:-all}: /"
  done
done
echo "## vtkUrbanMeshLASReader (pvpython vtkread.py)"
export PYTHONPATH="$build/lib/python3/dist-packages"
for c in all 1 2; do
  pvpython "$here/vtkread.py" "$big" $c 2>&1 | grep -E "Recentre|VmHWM"
done
echo "## CLI (/usr/bin/time: wall s, user s, system s, peak RSS KiB)"
"$build/bin/urbanmesh" info "$big" > /dev/null
/usr/bin/time -f "urbanmesh info: %e s wall, %U user, %S sys, %M KiB peak" \
  "$build/bin/urbanmesh" info "$big" | grep points:
for c in "" 1 2; do
  /usr/bin/time -f "urbanmesh convert -o .las ${c:+--classes $c}: %e s wall, %U user, %S sys, %M KiB peak" \
    "$build/bin/urbanmesh" convert "$big" -o "$tmp/out.las" ${c:+--classes $c}
done
rm -f "$tmp/out.las"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
