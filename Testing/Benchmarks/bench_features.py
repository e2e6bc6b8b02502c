"""Benchmark of vtkStructureTensorFeatures (issue 4): time and peak memory on a ~750k-vertex mesh,
and a comparison of the vertices it marks with a simple peer, the dihedral-angle sharp edges of
the mesh (vtkFeatureEdges), with a picture of each.

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
      python3 Testing/Benchmarks/bench_features.py [mesh.ply] [--angle 30] [--out DIR]

(pvpython in the ParaView flavour, /usr/bin/python3 in the stock one; pictures need an X server:
xvfb-run -a). Default mesh: ../shared/data/meshes/ahn3_02533_poisson_d11.ply (742,455 vertices).
"""
import argparse
import os
import sys
import time

import um_process_stats
import urbanmesh
from vtkmodules.vtkCommonCore import vtkIdList
from vtkmodules.vtkFiltersCore import vtkFeatureEdges, vtkPolyDataNormals
from vtkmodules.vtkIOPLY import vtkPLYReader

here = os.path.dirname(os.path.abspath(__file__))
default_mesh = os.path.join(here, "..", "..", "..", "shared", "data", "meshes",
                            "ahn3_02533_poisson_d11.ply")
parser = argparse.ArgumentParser()
parser.add_argument("mesh", nargs="?", default=default_mesh)
parser.add_argument("--angle", type=float, default=30.0, help="dihedral angle of a sharp edge")
parser.add_argument("--threads", type=int, default=2)
parser.add_argument("--out", default="urbanmesh-bench-features")
parser.add_argument("--no-pictures", action="store_true")
args = parser.parse_args()

reader = vtkPLYReader()
reader.SetFileName(args.mesh)
reader.Update()
mesh = reader.GetOutput()
n = mesh.GetNumberOfPoints()
if n == 0:
    sys.exit("bench_features: cannot read " + args.mesh)
rss0 = um_process_stats.peak_rss_kb() / 1024.0

features = urbanmesh.vtkStructureTensorFeatures()
features.SetInputData(mesh)
features.SetNumberOfThreads(args.threads)
t0 = time.perf_counter()
features.Update()
elapsed = time.perf_counter() - t0
rss1 = um_process_stats.peak_rss_kb() / 1024.0
marked = features.GetOutput().GetPointData().GetArray("IsFeature")
ours = {i for i in range(n) if marked.GetValue(i)}
print("mesh %s: %d vertices, %d faces" % (os.path.basename(args.mesh), n, mesh.GetNumberOfPolys()))
print("vtkStructureTensorFeatures, %d threads: %.2f s wall, peak RSS %.0f MB (%.0f MB before: "
      "%.0f bytes per vertex above the loaded mesh); %d features (%.1f%%), mean spacing %.4f" % (
          args.threads, elapsed, rss1, rss0, (rss1 - rss0) * 1024 * 1024 / n, len(ours),
          100.0 * len(ours) / n, features.GetUsedMeanSpacing()))

# Peer: vertices on sharp (dihedral > angle), boundary or non-manifold edges of the mesh.
edges = vtkFeatureEdges()
edges.SetInputData(mesh)
edges.SetFeatureAngle(args.angle)
edges.FeatureEdgesOn()
edges.BoundaryEdgesOn()
edges.NonManifoldEdgesOn()
edges.ManifoldEdgesOff()
edges.ColoringOff()
t0 = time.perf_counter()
edges.Update()
peer_time = time.perf_counter() - t0
# vtkFeatureEdges makes new points: map them back to mesh vertices through a locator.
from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator  # noqa: E402
locator = vtkStaticPointLocator()
locator.SetDataSet(mesh)
locator.BuildLocator()
peer = set()
ep = edges.GetOutput().GetPoints()
for i in range(ep.GetNumberOfPoints() if ep else 0):
    peer.add(locator.FindClosestPoint(ep.GetPoint(i)))

# Overlap, also with a tolerance: a marked vertex within one ring of a peer vertex counts.
both = ours & peer
def ring(ids):
    out = set(ids)
    cells = vtkIdList()
    pts = vtkIdList()
    for v in ids:
        mesh.GetPointCells(v, cells)
        for c in range(cells.GetNumberOfIds()):
            mesh.GetCellPoints(cells.GetId(c), pts)
            out.update(pts.GetId(k) for k in range(pts.GetNumberOfIds()))
    return out
mesh.BuildLinks()
peer_ring = ring(peer)
ours_ring = ring(ours)
print("peer (dihedral > %.0f deg, boundary, non-manifold edges): %d vertices (%.1f%%), %.2f s" % (
    args.angle, len(peer), 100.0 * len(peer) / n, peer_time))
print("overlap: %d vertices in both; Jaccard %.3f" % (len(both), len(both) / max(1, len(ours | peer))))
print("ours within one ring of a peer vertex: %.1f%%; peer within one ring of ours: %.1f%%" % (
    100.0 * len(ours & peer_ring) / max(1, len(ours)), 100.0 * len(peer & ours_ring) / max(1, len(peer))))

if args.no_pictures:
    sys.exit(0)
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray  # noqa: E402
from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,  # noqa: E402
                                         vtkRenderWindow, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
from vtkmodules.vtkIOImage import vtkPNGWriter  # noqa: E402
os.makedirs(args.out, exist_ok=True)

def picture(name, selected):
    colours = vtkUnsignedCharArray()
    colours.SetNumberOfComponents(3)
    colours.SetNumberOfTuples(n)
    for i in range(n):
        colours.SetTuple3(i, *((220, 40, 30) if i in selected else (215, 215, 205)))
    shown = mesh.NewInstance()
    shown.ShallowCopy(mesh)
    shown.GetPointData().SetScalars(colours)
    mapper = vtkPolyDataMapper()
    mapper.SetInputData(shown)
    actor = vtkActor()
    actor.SetMapper(mapper)
    renderer = vtkRenderer()
    renderer.AddActor(actor)
    renderer.SetBackground(1, 1, 1)
    window = vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.AddRenderer(renderer)
    window.SetSize(900, 700)
    renderer.ResetCamera()
    cam = renderer.GetActiveCamera()
    cam.Elevation(-35)
    cam.SetViewUp(0, 0, 1)
    renderer.ResetCamera()
    window.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtkPNGWriter()
    writer.SetFileName(os.path.join(args.out, name))
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print("wrote", os.path.join(args.out, name))

picture("features_structure_tensor.png", ours)
picture("features_dihedral.png", peer)
