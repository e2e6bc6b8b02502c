#!/bin/bash
# The tiled pipeline over MPI ranks (vtkUrbanMeshTiledPipeline via
# Examples/Python/pvbatch_tiled_pipeline.py): wall time of pvbatch alone against
# mpirun -np 2 pvbatch --symmetric on a generated district (make_district.py), one thread per
# rank, and the md5 of both merged meshes (they must be equal).
#   bench_tiles_mpi.sh BUILD_DIR WORK_DIR [POINTS=1000000] [SHARED=/work/shared]
set -euo pipefail
BUILD=$(realpath "$1"); WORK=$2; POINTS=${3:-1000000}; SHARED=${4:-/work/shared}
HERE=$(cd "$(dirname "$0")" && pwd)
SCRIPT="$HERE/../../Examples/Python/pvbatch_tiled_pipeline.py"
export PYTHONPATH="$BUILD/lib/python3/dist-packages" LD_LIBRARY_PATH="$BUILD/lib"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$WORK"; cd "$WORK"
district=district_${POINTS}.ply
[ -f "$district" ] || /usr/bin/python3 "$HERE/make_district.py" "$district" "$POINTS" --scans "$SHARED/data/city3d"
args=("$district" --tile-size 60 --tile-margin 6 --depth 9 --keep 0.1 --trim 1 --threads 1 --quiet)
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
for n in 1 2; do
  rm -rf "np$n"
  if [ "$n" = 1 ]; then cmd=(pvbatch "$SCRIPT" "${args[0]}" "np$n" "${args[@]:1}")
  else cmd=(mpirun -np "$n" pvbatch --symmetric "$SCRIPT" "${args[0]}" "np$n" "${args[@]:1}"); fi
  echo "== N=$n: ${cmd[*]}"
  /usr/bin/time -f "N=$n wall %e s, user %U s, sys %S s, max RSS of one rank %M KiB" "${cmd[@]}"
  echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
done
md5sum np1/merged.ply np2/merged.ply
cmp np1/merged.ply np2/merged.ply && echo "merged meshes identical"
