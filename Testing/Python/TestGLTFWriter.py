"""vtkUrbanMeshGLTFWriter through the Python wrapping (vtkmodules; /usr/bin/python3 or pvpython):
a sphere at RD-size coordinates written as plain glb and read back here (positions within 1 mm,
indices equal, the offset in the node), with Draco (smaller, the extension required), with a
scalar colour array (COLOR_0), and bad input (no file, one error)."""
import json
import os
import struct
import sys
import tempfile

import urbanmesh
from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkFiltersCore import vtkElevationFilter
from vtkmodules.vtkFiltersSources import vtkSphereSource

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL", what)


def read_glb(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack_from("<III", data, 0)
    assert magic == 0x46546C67 and version == 2 and length == len(data), "bad glb header"
    jlen, jtype = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20:20 + jlen])
    binary = b""
    if 20 + jlen < len(data):
        blen, _ = struct.unpack_from("<II", data, 20 + jlen)
        binary = data[28 + jlen:28 + jlen + blen]
    return doc, binary


def accessor(doc, binary, index, fmt, width):
    a = doc["accessors"][index]
    view = doc["bufferViews"][a["bufferView"]]
    stride = view.get("byteStride", struct.calcsize("<" + fmt * width))
    start = view.get("byteOffset", 0) + a.get("byteOffset", 0)
    return [struct.unpack_from("<" + fmt * width, binary, start + i * stride) for i in range(a["count"])]


class Errors:
    def __init__(self, obj):
        self.count = 0
        obj.AddObserver(vtkCommand.ErrorEvent, self)

    def __call__(self, caller, event):
        self.count += 1


sphere = vtkSphereSource()
sphere.SetCenter(85123.456, 446789.012, 10.0)
sphere.SetRadius(5.0)
sphere.SetThetaResolution(24)
sphere.SetPhiResolution(16)
sphere.SetOutputPointsPrecision(1)  # double: float32 would already lose centimetres here
elevation = vtkElevationFilter()
elevation.SetInputConnection(sphere.GetOutputPort())
elevation.SetLowPoint(0, 0, 5)
elevation.SetHighPoint(0, 0, 15)
elevation.Update()
mesh = elevation.GetOutput()
tmp = tempfile.mkdtemp(prefix="gltfwriter")

# Plain float32: read back here.
writer = urbanmesh.vtkUrbanMeshGLTFWriter()
check(bool(writer.GetDraco()), "Draco is on by default")
writer.SetInputData(mesh)
writer.DracoOff()
plain = os.path.join(tmp, "plain.glb")
writer.SetFileName(plain)
writer.Write()
doc, binary = read_glb(plain)
prim = doc["meshes"][0]["primitives"][0]
t = doc["nodes"][0]["translation"]
b = mesh.GetBounds()
centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
check(abs(t[0] - centre[0]) < 1e-9 and abs(t[2] + centre[1]) < 1e-9 and abs(t[1] - centre[2]) < 1e-9,
      "node translation is the bbox centre in y-up axes: %s vs %s" % (t, centre))
check(all(abs(writer.GetOrigin()[k] - centre[k]) < 1e-9 for k in range(3)), "GetOrigin()")
pos = accessor(doc, binary, prim["attributes"]["POSITION"], "f", 3)
check(len(pos) == mesh.GetNumberOfPoints(), "point count %d vs %d" % (len(pos), mesh.GetNumberOfPoints()))
worst = 0.0
for i, p in enumerate(pos):
    world = (p[0] + t[0], -(p[2] + t[2]), p[1] + t[1])
    q = mesh.GetPoint(i)
    worst = max(worst, max(abs(world[k] - q[k]) for k in range(3)))
check(worst < 1e-3, "positions within 1 mm (worst %.2e m)" % worst)
idx = [i[0] for i in accessor(doc, binary, prim["indices"], "H", 1)]
tris = []
polys = mesh.GetPolys()
polys.InitTraversal()
from vtkmodules.vtkCommonCore import vtkIdList
ids = vtkIdList()
while polys.GetNextCell(ids):
    tris.extend(ids.GetId(k) for k in range(ids.GetNumberOfIds()))
check(idx == tris, "indices equal to the input's triangles")
check("NORMAL" in prim["attributes"], "normals written")
check("COLOR_0" not in prim["attributes"], "no colours unless asked")

# Scalar colours.
writer.SetColorArrayName("Elevation")
coloured = os.path.join(tmp, "coloured.glb")
writer.SetFileName(coloured)
writer.Write()
doc, binary = read_glb(coloured)
check("COLOR_0" in doc["meshes"][0]["primitives"][0]["attributes"], "Elevation mapped to COLOR_0")

# Draco.
writer.SetColorArrayName(None)
writer.DracoOn()
draco = os.path.join(tmp, "draco.glb")
writer.SetFileName(draco)
errors = Errors(writer)
writer.Write()
if errors.count == 0:
    doc, _ = read_glb(draco)
    check(doc.get("extensionsRequired") == ["KHR_draco_mesh_compression"], "Draco extension required")
    check(os.path.getsize(draco) < os.path.getsize(plain), "Draco smaller than float32")
else:
    print("note: this build has no Draco (the writer said so)")

# Bad input: a missing colour array, an empty surface. One error, no file.
bad = urbanmesh.vtkUrbanMeshGLTFWriter()
bad_errors = Errors(bad)
bad.SetInputData(mesh)
bad.SetColorArrayName("NoSuchArray")
missing = os.path.join(tmp, "missing.glb")
bad.SetFileName(missing)
bad.Write()
check(bad_errors.count == 1 and not os.path.exists(missing), "missing colour array: one error, no file")
bad.SetColorArrayName(None)
bad.SetInputData(vtkPolyData())
empty = os.path.join(tmp, "empty.glb")
bad.SetFileName(empty)
bad.Write()
check(bad_errors.count == 2 and not os.path.exists(empty), "empty input: one error, no file")
check("PositionTolerance" in str(writer), "PrintSelf")
print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
