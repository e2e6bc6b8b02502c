"""The LOD chain through the plugin (pvpython): the proxy exists with the XML defaults (Levels 0.1
0.03 0.01, the decimator's properties, the budget hidden), and on a real Poisson surface of a scan
with its features the levels are nested in face count, each one manifold, their distances to the
input grow level by level, and the blocks are identical with 1 and 2 threads."""
import argparse
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm
from vtkmodules.vtkFiltersCore import vtkFeatureEdges

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--input", required=True)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())


def check(cond, what):
    if not cond:
        print("FAILED:", what)
        sys.exit(1)


check("FeaturePreservingLODChain" in globals(), "FeaturePreservingLODChain is in paraview.simple")
scan = PLYReader(FileNames=[args.input])
surface = PoissonSurface(Input=scan, Depth=7, TrimDistance=1.5)
features = StructureTensorFeatures(Input=surface)
features.UpdatePipeline()


def run(threads):
    lod = FeaturePreservingLODChain(Input=features, NumberOfThreads=threads)
    lod.UpdatePipeline()
    return lod, sm.Fetch(lod)


lod, one = run(1)
levels = list(lod.Levels)
check(levels == [0.1, 0.03, 0.01], "Levels default 0.1 0.03 0.01 (%r)" % levels)
decimate = FeaturePreservingDecimate(Input=features)
for name in ("FeaturePenalty", "CostFunction", "BoundaryWeight", "PenaltyScale"):
    mine = sm.vtkSMPropertyHelper(lod.SMProxy, name).GetAsDouble()
    theirs = sm.vtkSMPropertyHelper(decimate.SMProxy, name).GetAsDouble()
    check(mine == theirs, "%s: the decimator's default (%g, %g)" % (name, mine, theirs))
Delete(decimate)
hidden = lod.SMProxy.GetProperty("TargetReduction").GetPanelVisibility()
check(hidden == "never", "Target Reduction hidden (%s)" % hidden)
check(one.GetNumberOfBlocks() == 3, "one block a level (%d)" % one.GetNumberOfBlocks())
faces = surface.GetDataInformation().GetNumberOfCells()
last_faces, last_mean = faces + 1, 0.0
for i in range(3):
    block = one.GetBlock(i)
    n = block.GetNumberOfPolys()
    check(n < last_faces, "level %d nested: %d faces after %d" % (i, n, last_faces))
    # At 1% this surface's topology (12 pieces, 50 handles, kept by PreserveTopology) holds
    # about 650 faces whatever the cost: then the level must say so (TargetNotReached).
    stopped = block.GetFieldData().GetArray("TargetNotReached").GetValue(0) != 0
    check(n <= int(levels[i] * faces) + 1 or (stopped and n < last_faces),
          "level %d at its budget or flagged (%d of %d)" % (i, n, faces))
    edges = vtkFeatureEdges()
    edges.SetInputData(block)
    edges.BoundaryEdgesOff()
    edges.FeatureEdgesOff()
    edges.ManifoldEdgesOff()
    edges.NonManifoldEdgesOn()
    edges.Update()
    check(edges.GetOutput().GetNumberOfLines() == 0, "level %d manifold" % i)
    fd = block.GetFieldData()
    check(fd.GetArray("KeepFraction").GetValue(0) == levels[i], "level %d keep fraction" % i)
    mean = fd.GetArray("InputToLevelMean").GetValue(0)
    check(mean > last_mean, "level %d mean distance grows (%g after %g)" % (i, mean, last_mean))
    check(fd.GetArray("Hausdorff").GetValue(0) >= fd.GetArray("InputToLevelMax").GetValue(0),
          "level %d Hausdorff >= one-sided max" % i)
    last_faces, last_mean = n, mean

_, two = run(2)
for i in range(3):
    a, b = one.GetBlock(i), two.GetBlock(i)
    same = a.GetNumberOfPoints() == b.GetNumberOfPoints() and \
        a.GetNumberOfPolys() == b.GetNumberOfPolys() and \
        all(a.GetPoint(k) == b.GetPoint(k) for k in range(a.GetNumberOfPoints()))
    check(same, "level %d identical with 1 and 2 threads" % i)
print("PASSED")
