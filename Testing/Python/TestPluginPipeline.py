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
print("faces %d -> %d, Hausdorff %.4f m, ratio %.3f" % (faces, kept, hausdorff, ratio))
print("PASSED")
