"""A surface decimated in ParaView and saved as a Draco-compressed glTF binary, as File > Save
Data > glTF binary (UrbanMesh) does (ParaView flavour):
    PV_PLUGIN_PATH=<build>/lib/paraview-5.11/plugins/UrbanMesh pvbatch pvpython_gltf_export.py mesh.ply out.glb
The .glb keeps the mesh's real coordinates (float32 about the bbox centre, the centre in the
node); for levels of detail and a 3D Tiles tileset use `urbanmesh export`."""
import os
import sys

from paraview.simple import *  # noqa: F401,F403

mesh_file, out_file = sys.argv[1], sys.argv[2]
mesh = PLYReader(FileNames=[mesh_file])
decimated = FeaturePreservingDecimate(Input=mesh, TargetReduction=0.9, FeaturePenalty="None (plain QEM)")
SaveData(out_file, proxy=decimated, Draco=1, PositionTolerance=0.001)
size = os.path.getsize(out_file) if os.path.exists(out_file) else 0
print("wrote %s: %d bytes" % (out_file, size))
sys.exit(0 if size > 0 else 1)
