"""Exit 0 when a PNG screenshot is not empty: it must hold many distinct colours, not only the
background. Usage: pvpython CheckScreenshot.py shot.png"""
import sys

from vtkmodules.vtkIOImage import vtkPNGReader
from vtkmodules.util.numpy_support import vtk_to_numpy

reader = vtkPNGReader()
reader.SetFileName(sys.argv[1])
reader.Update()
image = reader.GetOutput()
pixels = vtk_to_numpy(image.GetPointData().GetScalars())
if pixels.ndim == 1:
    pixels = pixels.reshape(-1, 1)
colours = {tuple(p) for p in pixels[:, :3][::7]}
background = tuple(pixels[0, :3])
share = (pixels[:, :3] == background).all(axis=1).mean()
print("%s: %d distinct colours, %.1f%% background" % (sys.argv[1], len(colours), 100 * share))
sys.exit(0 if len(colours) > 20 and share < 0.98 else 1)
