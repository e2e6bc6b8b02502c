"""Run inside the ParaView GUI (paraview --script=...): loads the plugin, opens the Tiled Pipeline
source on a scan in 2 x 2 tiles (its other properties at their XML defaults), shows the merged
mesh, saves a screenshot and quits the application."""
import os
import sys

from paraview.simple import *  # noqa: F401,F403

LoadPlugin(os.environ["URBANMESH_PLUGIN"], remote=False, ns=globals())
tiled = TiledPipeline(InputFileName=os.environ["URBANMESH_INPUT"], TileSize=24, TrimDistance=1)
view = GetActiveViewOrCreate("RenderView")
display = Show(tiled, view)
display.SetRepresentationType("Surface With Edges")
view.ViewSize = [800, 600]
view.ResetCamera()
Render(view)
faces = tiled.GetDataInformation().GetNumberOfCells()
print("tiled pipeline in the GUI: %d faces" % faces, flush=True)
if faces > 0:
    SaveScreenshot(os.environ["URBANMESH_SHOT"], view, ImageResolution=[800, 600])

# As GuiPipeline.py: no handle on the GUI's event loop, so end the process once the screenshot
# is on disk (no screenshot when the source gave nothing: the test then fails).
sys.stdout.flush()
os._exit(0)
