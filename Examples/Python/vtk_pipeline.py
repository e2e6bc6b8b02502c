"""The UrbanMesh pipeline with plain vtkmodules (stock VTK flavour, /usr/bin/python3):
    PYTHONPATH=<build>/lib/python3/dist-packages python3 vtk_pipeline.py scan.ply out.ply"""
import sys

import urbanmesh
from vtkmodules.vtkIOPLY import vtkPLYReader, vtkPLYWriter

scan_file, out_file = sys.argv[1], sys.argv[2]
reader = vtkPLYReader()
reader.SetFileName(scan_file)
surface = urbanmesh.vtkPoissonSurface()
surface.SetInputConnection(reader.GetOutputPort())
surface.SetDepth(8)
surface.SetTrimDistance(1.5)
features = urbanmesh.vtkStructureTensorFeatures()
features.SetInputConnection(surface.GetOutputPort())
decimate = urbanmesh.vtkFeaturePreservingDecimate()
decimate.SetInputConnection(features.GetOutputPort())
decimate.SetTargetReduction(0.9)
compare = urbanmesh.vtkHausdorffCompare()
compare.SetReferenceConnection(surface.GetOutputPort())
compare.SetComparedConnection(decimate.GetOutputPort())
compare.Update()
print("faces %d -> %d (ratio %.3f); mean %.4f, RMS %.4f, Hausdorff %.4f" % (
    surface.GetOutput().GetNumberOfPolys(), decimate.GetOutput().GetNumberOfPolys(),
    compare.GetCompressionRatio(), compare.GetReferenceToComparedMean(),
    compare.GetReferenceToComparedRMS(), compare.GetHausdorff()))
writer = vtkPLYWriter()
writer.SetInputConnection(decimate.GetOutputPort())
writer.SetFileName(out_file)
writer.SetFileTypeToBinary()
sys.exit(0 if writer.Write() == 1 and decimate.GetOutput().GetNumberOfPolys() > 0 else 1)
