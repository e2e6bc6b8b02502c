"""The ParaView macro Plugin/Macros/UrbanMeshPipeline.py builds the whole pipeline below the
active source and renders it."""
import argparse
import importlib.util
import sys

from paraview.simple import *  # noqa: F401,F403

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--input", required=True)
parser.add_argument("--macro", required=True)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())

scan = PLYReader(FileNames=[args.input])
SetActiveSource(scan)
spec = importlib.util.spec_from_file_location("urbanmesh_macro", args.macro)
macro = importlib.util.module_from_spec(spec)
spec.loader.exec_module(macro)
stages = macro.build_pipeline(depth=7)
for key in ("surface", "features", "decimated", "compare"):
    if key not in stages:
        print("FAILED: the macro did not add", key)
        sys.exit(1)
faces = stages["decimated"].GetDataInformation().GetNumberOfCells()
if faces <= 0:
    print("FAILED: no decimated faces")
    sys.exit(1)
print("PASSED")
