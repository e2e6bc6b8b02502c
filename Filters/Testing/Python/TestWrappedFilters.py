"""The Python-wrapped UrbanMesh filters in a vtkmodules pipeline: every class imports, the
whole pipeline runs on a synthetic scan, properties round-trip, bad input raises no crash."""
import math
import sys

import urbanmesh
from vtkmodules.vtkCommonCore import vtkCommand, vtkPoints, vtkFloatArray
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkCellArray
from vtkmodules.vtkFiltersSources import vtkSphereSource


def check(cond, what):
    if not cond:
        print("FAILED:", what)
        sys.exit(1)


for name in ("vtkPoissonSurface", "vtkStructureTensorFeatures",
             "vtkFeaturePreservingDecimate", "vtkHausdorffCompare"):
    check(hasattr(urbanmesh, name), "urbanmesh exports " + name)

# Points on a sphere of radius 1 with outward normals.
n = 4000
pts = vtkPoints()
pts.SetDataTypeToDouble()
normals = vtkFloatArray()
normals.SetName("Normals")
normals.SetNumberOfComponents(3)
golden = math.pi * (3 - math.sqrt(5))
for i in range(n):
    z = 1 - 2 * (i + 0.5) / n
    r = math.sqrt(1 - z * z)
    p = (r * math.cos(golden * i), r * math.sin(golden * i), z)
    pts.InsertNextPoint(p)
    normals.InsertNextTuple3(*p)
cloud = vtkPolyData()
cloud.SetPoints(pts)
cloud.GetPointData().SetNormals(normals)

poisson = urbanmesh.vtkPoissonSurface()
poisson.SetInputData(cloud)
poisson.SetDepth(6)
check(poisson.GetDepth() == 6, "Depth round-trips")
poisson.SetDepth(40)
check(poisson.GetDepth() == 12, "Depth is clamped to 12")
poisson.SetDepth(6)
features = urbanmesh.vtkStructureTensorFeatures()
features.SetInputConnection(poisson.GetOutputPort())
decimate = urbanmesh.vtkFeaturePreservingDecimate()
decimate.SetInputConnection(features.GetOutputPort())
decimate.SetTargetReduction(0.8)
compare = urbanmesh.vtkHausdorffCompare()
compare.SetReferenceConnection(poisson.GetOutputPort())
compare.SetComparedConnection(decimate.GetOutputPort())
compare.Update()

surface = poisson.GetOutput()
check(surface.GetNumberOfPolys() > 500, "Poisson gives a surface")
check(features.GetOutput().GetPointData().GetArray("IsFeature") is not None, "IsFeature written")
faces = decimate.GetOutput().GetNumberOfPolys()
check(abs(faces - 0.2 * surface.GetNumberOfPolys()) <= 2, "decimation meets its target")
check(0 <= compare.GetHausdorff() < 0.1, "the decimated sphere stays near the original")
check(abs(compare.GetCompressionRatio() - faces / surface.GetNumberOfPolys()) < 1e-12,
      "compression ratio = compared faces / reference faces")
table = compare.GetOutputDataObject(2)
check(table.GetColumnByName("ReferenceToCompared_RMS") is not None, "statistics table")

# The LOD chain: the decimator's properties, one block a level, its distances as field data.
lod = urbanmesh.vtkFeaturePreservingLODChain()
check(isinstance(lod, urbanmesh.vtkFeaturePreservingDecimate), "the LOD chain is a decimator")
lod.SetInputConnection(features.GetOutputPort())
lod.SetNumberOfLevels(2)
lod.SetLevel(0, 0.2)
lod.SetLevel(1, 0.05)
lod.Update()
blocks = lod.GetOutput()
check(blocks.GetNumberOfBlocks() == 2, "one block a level")
check(blocks.GetBlock(0).GetNumberOfPolys() == faces, "the first level is the 20% decimation")
check(blocks.GetBlock(1).GetNumberOfPolys() < faces, "the second level is coarser")
mean = [blocks.GetBlock(i).GetFieldData().GetArray("InputToLevelMean").GetValue(0) for i in (0, 1)]
check(0 < mean[0] < mean[1] < 0.1, "mean distances to the input grow level by level")

# Bad input: an error event, no exception, no crash.
errors = []
decimate2 = urbanmesh.vtkFeaturePreservingDecimate()
decimate2.AddObserver(vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
decimate2.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda o, e: None)
decimate2.SetInputData(vtkPolyData())
decimate2.Update()
check(len(errors) == 1, "empty input reports one error")
print("PASSED")
