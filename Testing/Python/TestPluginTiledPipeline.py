"""The Tiled Pipeline source of the plugin (vtkUrbanMeshTiledPipeline) from paraview.simple, with
its XML defaults (only the input and the tile size given), on a small generated district: four
copies of a scan in a 2 x 2 grid (make_district.py), cut into 4 x 3 tiles whose seams cross the
buildings. Its output must be the merged mesh: on the global budget (within 1%), double points,
no boundary edge on a seam plane and no duplicate vertex (check_tiled_mesh.py); with an Output
File Name and a Tile Directory the same mesh is also on disk (same points and faces) with one
file per tile run; nothing is left in the scratch parent; a missing input gives an empty output
and writes nothing.

  pvpython TestPluginTiledPipeline.py --plugin UrbanMesh.so --benchmarks Testing/Benchmarks
                                     --scans DIR --workdir DIR"""
import argparse
import glob
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import VTK_DOUBLE

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--benchmarks", required=True, help="Testing/Benchmarks (generator, checker)")
parser.add_argument("--scans", required=True, help="the shared city3d scans")
parser.add_argument("--workdir", required=True)
parser.add_argument("--python", default="/usr/bin/python3", help="a python3 with numpy")
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
sys.path.insert(0, args.benchmarks)
from check_tiled_mesh import read_ply  # noqa: E402
import urbanmesh  # noqa: E402,F401  (the wrapped class behind GetClientSideObject())

failures = []


def fail(what):
    print("FAILED:", what, flush=True)
    failures.append(what)


def mesh_of(polydata):
    pts = vtk_to_numpy(polydata.GetPoints().GetData()) if polydata.GetPoints() else np.zeros((0, 3))
    conn = vtk_to_numpy(polydata.GetPolys().GetConnectivityArray()) if polydata.GetNumberOfCells() \
        else np.zeros(0, dtype=np.int64)
    return np.asarray(pts, dtype=np.float64), np.asarray(conn, dtype=np.int64).reshape(-1, 3)


def write_ply(path, pts, tri):
    with open(path, "wb") as f:
        f.write(("ply\nformat binary_little_endian 1.0\nelement vertex %d\nproperty double x\n"
                 "property double y\nproperty double z\nelement face %d\n"
                 "property list uchar int vertex_indices\nend_header\n" % (len(pts), len(tri))
                 ).encode("ascii"))
        f.write(np.ascontiguousarray(pts, dtype="<f8").tobytes())
        rec = np.zeros(len(tri), dtype=[("n", "u1"), ("i", "<i4", (3,))])
        rec["n"] = 3
        rec["i"] = tri
        f.write(rec.tobytes())


def leftovers():
    pid = os.getpid()
    return glob.glob(os.path.join(tempfile.gettempdir(), ".urbanmesh_merged_%d_*" % pid)) + \
        glob.glob(os.path.join(tempfile.gettempdir(), ".urbanmesh_tiles_%d_*" % pid))


shutil.rmtree(args.workdir, ignore_errors=True)
os.makedirs(args.workdir)
district = os.path.join(args.workdir, "grid4.ply")
subprocess.run([args.python, os.path.join(args.benchmarks, "make_district.py"), district, "60456",
                "--only", "ahn3_00303.ply", "--row-width", "105", "--gap", "4",
                "--scans", args.scans], check=True)

# 1. XML defaults: the output is the merged mesh, made through a temporary file.
source = TiledPipeline(InputFileName=district, TileSize=30)
source.UpdatePipeline()
vtk_source = source.GetClientSideObject()
tiles = (vtk_source.GetTilesX(), vtk_source.GetTilesY())
target = vtk_source.GetGlobalTargetFaces()
print("defaults: %d x %d tiles, %d run, margin %s, target %d, final %d faces, %s" % (
    tiles[0], tiles[1], vtk_source.GetTilesRun(), source.TileMargin, target,
    vtk_source.GetFinalFaces(), vtk_source.GetParallelMode()), flush=True)
output = sm.Fetch(source)
pts, tri = mesh_of(output)
if min(tiles) < 3 or vtk_source.GetTilesRun() < 4:  # 91 x 86 m in tiles of 30 m: 4 x 3
    fail("expected at least 3 x 3 tiles, 4 of them run: %r, %d run" % (
        tiles, vtk_source.GetTilesRun()))
if len(tri) == 0 or len(tri) != vtk_source.GetFinalFaces():
    fail("output has %d faces, the pipeline reported %d" % (len(tri), vtk_source.GetFinalFaces()))
if target <= 0 or abs(len(tri) - target) > 0.01 * target:
    fail("output %d faces against the global target %d" % (len(tri), target))
if output.GetPoints() is None or output.GetPoints().GetDataType() != VTK_DOUBLE:
    fail("the output points are not double (UTM coordinates would lose their millimetres)")
if leftovers():
    fail("left in the temporary folder: %s" % leftovers())
fetched = os.path.join(args.workdir, "fetched.ply")
write_ply(fetched, pts, tri)
check = subprocess.run(
    [args.python, os.path.join(args.benchmarks, "check_tiled_mesh.py"), fetched,
     "--origin", repr(vtk_source.GetOriginX()), repr(vtk_source.GetOriginY()),
     "--size", repr(vtk_source.GetTileEdge()), "--nx", str(tiles[0]), "--ny", str(tiles[1]),
     "--max-seam-boundary", "0", "--max-duplicates", "0", "--expect-faces", str(target)],
    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
print(check.stdout, flush=True)
if check.returncode != 0:
    fail("the output failed the seam check")

# 2. With an output file and a tile folder: the same mesh on disk, one file per tile run.
merged = os.path.join(args.workdir, "out", "merged.ply")
tile_dir = os.path.join(args.workdir, "out", "tiles")
written = TiledPipeline(InputFileName=district, TileSize=30, OutputFileName=merged,
                                 TileDirectory=tile_dir)
written.UpdatePipeline()
pts2, tri2 = mesh_of(sm.Fetch(written))
if not os.path.isfile(merged):
    fail("no merged mesh written to %s" % merged)
else:
    disk_pts, disk_tri = read_ply(merged)
    if not (np.array_equal(disk_pts, pts2) and np.array_equal(disk_tri, tri2)):
        fail("the output differs from the merged mesh on disk")
if not (np.array_equal(pts, pts2) and np.array_equal(tri, tri2)):
    fail("two runs with the same options gave different meshes")
run = written.GetClientSideObject().GetTilesRun()
files = sorted(os.listdir(tile_dir)) if os.path.isdir(tile_dir) else []
if len(files) != run or not all(f.startswith("tile_") and f.endswith(".ply") for f in files):
    fail("%d tiles run, tile folder holds %r" % (run, files))
scratch = [f for f in os.listdir(os.path.dirname(merged)) if f.startswith(".urbanmesh_")]
if scratch:
    fail("scratch left next to the merged mesh: %r" % scratch)

# 3. A missing input: an error, an empty output, nothing written.
bad_out = os.path.join(args.workdir, "bad", "merged.ply")
bad = TiledPipeline(InputFileName=os.path.join(args.workdir, "no-such.ply"),
                             TileSize=30, OutputFileName=bad_out)
bad.UpdatePipeline()
if sm.Fetch(bad).GetNumberOfCells() != 0:
    fail("a missing input gave a non-empty output")
if os.path.exists(bad_out):
    fail("a missing input wrote %s" % bad_out)

if failures:
    print("%d failure(s)" % len(failures))
    sys.exit(1)
print("OK: the Tiled Pipeline source with its XML defaults gives the merged mesh, seams closed")
