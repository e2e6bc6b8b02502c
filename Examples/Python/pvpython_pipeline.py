"""The UrbanMesh pipeline in pvpython / pvbatch (ParaView flavour):
    PV_PLUGIN_PATH=<build>/lib/paraview-5.11/plugins/UrbanMesh pvbatch pvpython_pipeline.py scan.ply out.ply
(or LoadPlugin('<...>/UrbanMesh.so', ns=globals()) instead of PV_PLUGIN_PATH)."""
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

scan_file, out_file = sys.argv[1], sys.argv[2]
scan = PLYReader(FileNames=[scan_file])
surface = PoissonSurface(Input=scan, Depth=8, TrimDistance=1.5)
features = StructureTensorFeatures(Input=surface)
decimated = FeaturePreservingDecimate(Input=features, TargetReduction=0.9)
compare = HausdorffCompare(Reference=surface, Compared=decimated)
compare.UpdatePipeline()

stats = sm.Fetch(compare, idx=2)
value = lambda name: stats.GetColumnByName(name).GetValue(0)
print("faces %d -> %d (ratio %.3f); mean %.4f, RMS %.4f, Hausdorff %.4f" % (
    value("ReferenceFaces"), value("ComparedFaces"), value("CompressionRatio"),
    value("ReferenceToCompared_Mean"), value("ReferenceToCompared_RMS"), value("Hausdorff")))
SaveData(out_file, proxy=decimated, FileType="Binary")
if value("ComparedFaces") <= 0:
    sys.exit(1)
