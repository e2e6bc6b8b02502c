"""The glb writer in ParaView (pvpython/pvbatch): the writer proxy's defaults equal the VTK
class's (wrapped), SaveData picks it for .glb (File > Save Data), and the file it writes is a
glb whose node translation is the surface's bbox centre (y-up), Draco as the default says."""
import argparse
import json
import os
import struct
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--out", required=True)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
import urbanmesh  # noqa: E402  (the wrapped class, on PYTHONPATH)

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL", what)


sphere = Sphere(Center=[85123.456, 446789.012, 10.0], Radius=5.0, ThetaResolution=24, PhiResolution=16)
sphere.UpdatePipeline()
# The Python name comes from the proxy's label ("glTF binary (UrbanMesh)").
proxy = sm.writers.glTFbinaryUrbanMesh(Input=sphere, FileName=args.out)
cls = urbanmesh.vtkUrbanMeshGLTFWriter()
defaults = {
    "Draco": int(cls.GetDraco()),
    "PositionTolerance": cls.GetPositionTolerance(),
    "Quantize": int(cls.GetQuantize()),
    "WriteNormals": int(cls.GetWriteNormals()),
    "ColorRange": list(cls.GetColorRange()),
}
for name, want in defaults.items():
    got = proxy.GetPropertyValue(name)
    got = list(got) if isinstance(want, list) else got
    if isinstance(want, float):
        check(abs(got - want) < 1e-12, "%s: proxy %s, class %s" % (name, got, want))
    else:
        check(got == want, "%s: proxy %s, class %s" % (name, got, want))
check(proxy.GetPropertyValue("ColorArrayName") in ("", None) and cls.GetColorArrayName() is None,
      "ColorArrayName: empty in both")
del proxy

if os.path.exists(args.out):
    os.remove(args.out)
SaveData(args.out, proxy=sphere)
check(os.path.exists(args.out), "SaveData wrote %s" % args.out)
if os.path.exists(args.out):
    data = open(args.out, "rb").read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    check(magic == 0x46546C67 and version == 2 and length == len(data), "glb header")
    jlen = struct.unpack_from("<I", data, 12)[0]
    doc = json.loads(data[20:20 + jlen])
    t = doc["nodes"][0]["translation"]
    b = sphere.GetDataInformation().GetBounds()
    check(abs(t[0] - (b[0] + b[1]) / 2) < 1e-3 and abs(t[2] + (b[2] + b[3]) / 2) < 1e-3,
          "node translation %s is the bbox centre" % t)
    check(("KHR_draco_mesh_compression" in doc.get("extensionsRequired", [])) == bool(defaults["Draco"]),
          "Draco as the default says")
print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
