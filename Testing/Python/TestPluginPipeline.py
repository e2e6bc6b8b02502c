"""The UrbanMesh plugin in pvbatch/pvpython: the four filters exist in paraview.simple (loaded
with LoadPlugin, or found through PV_PLUGIN_PATH), run as a pipeline on a real scan, and give
sane results."""
import argparse
import math
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", help="UrbanMesh.so; without it PV_PLUGIN_PATH must find it")
parser.add_argument("--input", required=True)
args = parser.parse_args()
if args.plugin:
    LoadPlugin(args.plugin, remote=False, ns=globals())


def check(cond, what):
    if not cond:
        print("FAILED:", what)
        sys.exit(1)


for name in ("PoissonSurface", "StructureTensorFeatures", "FeaturePreservingDecimate",
             "HausdorffCompare"):
    check(name in globals(), name + " is in paraview.simple")

scan = PLYReader(FileNames=[args.input])
surface = PoissonSurface(Input=scan, Depth=7, TrimDistance=1.5)
features = StructureTensorFeatures(Input=surface)
# Updated before the decimator is made, as in the GUI (Apply, then the next filter): array-list
# domains fill their defaults from the input's arrays only when it has data information.
features.UpdatePipeline()
# 3%: a small budget is only reachable when nothing but the feature penalty holds vertices back
# (with every feature vertex locked, as a Locked Array taken from the active scalars did, the
# decimation stops far above it).
decimated = FeaturePreservingDecimate(Input=features, TargetReduction=0.97)
# ParaView users get the XML default: the boundary weight documented since issue 16 (it was 1000)
bw = sm.vtkSMPropertyHelper(decimated.SMProxy, "BoundaryWeight").GetAsDouble()
check(bw == 1.0, "Boundary Weight default 1 (%g)" % bw)
compare = HausdorffCompare(Reference=surface, Compared=decimated)
compare.UpdatePipeline()

faces = surface.GetDataInformation().GetNumberOfCells()
kept = decimated.GetDataInformation().GetNumberOfCells()
check(faces > 1000, "Poisson surface has faces (%d)" % faces)
target = 0.03 * faces
check(abs(kept - target) <= max(2, 0.01 * target),
      "decimated to 3%% within 1%% (%d of %d, target %.0f)" % (kept, faces, target))
mask = features.PointData["IsFeature"]
check(mask is not None and mask.GetRange()[1] == 1, "features marked")
table = sm.Fetch(compare, idx=2)
hausdorff = table.GetColumnByName("Hausdorff").GetValue(0)
ratio = table.GetColumnByName("CompressionRatio").GetValue(0)
check(math.isfinite(hausdorff) and hausdorff > 0, "finite Hausdorff distance (%g)" % hausdorff)
check(abs(ratio - kept / faces) < 1e-9, "compression ratio")
# The feature measures' defaults come from the XML, not the VTK class: check what the proxy got.
defaults = {"ComputeFeatureMeasures": 1, "Spacing": 0.0, "ReferenceCreaseAngle": 30.0,
            "ComparedCreaseAngle": 20.0, "CreaseAngleRadius": 1.0, "RecallTolerance": 0.25,
            "FeatureArrayName": "IsFeature"}
for prop, value in defaults.items():
    got = compare.GetPropertyValue(prop)
    check(got == value, "HausdorffCompare.%s default %r (got %r)" % (prop, value, got))
recall = table.GetColumnByName("CreaseRecall")
deviation = table.GetColumnByName("NormalDeviationMean")
check(recall is not None and 0 <= recall.GetValue(0) <= 1, "crease recall in [0, 1]")
check(deviation is not None and 0 <= deviation.GetValue(0) < 90, "normal deviation")
print("faces %d -> %d, Hausdorff %.4f m, ratio %.3f, crease recall %.3f, normal deviation %.2f deg"
      % (faces, kept, hausdorff, ratio, recall.GetValue(0), deviation.GetValue(0)))
print("PASSED")
