"""Run inside the ParaView GUI (paraview --script=...): loads the plugin, applies the whole
pipeline to a scan, saves a screenshot and quits the application."""
import os
import sys

from paraview.simple import *  # noqa: F401,F403

LoadPlugin(os.environ["URBANMESH_PLUGIN"], remote=False, ns=globals())
scan = PLYReader(FileNames=[os.environ["URBANMESH_INPUT"]])
surface = PoissonSurface(Input=scan, Depth=7, TrimDistance=1.5)
features = StructureTensorFeatures(Input=surface)
decimated = FeaturePreservingDecimate(Input=features, TargetReduction=0.9)
view = GetActiveViewOrCreate("RenderView")
display = Show(decimated, view)
ColorBy(display, ("POINTS", "FeatureClass"))
display.SetRepresentationType("Surface With Edges")
view.ViewSize = [800, 600]
view.ResetCamera()
Render(view)
SaveScreenshot(os.environ["URBANMESH_SHOT"], view, ImageResolution=[800, 600])

# ParaView's Python has no handle on the GUI's event loop: once the screenshot is on disk, end
# the process (it is a test: nothing else is left to save).
sys.stdout.flush()
os._exit(0)
