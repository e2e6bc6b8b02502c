"""Run inside the ParaView GUI (paraview --script=...): loads the plugin, opens a .las and the
same cloud as .laz the way File > Open does (OpenDataFile: the reader factory picks the reader
by the file's extension), shows the .las cloud coloured by Intensity, saves a screenshot and
quits. Quits without a screenshot (so the test fails) if a file is not given to UrbanMesh's
LAS reader or reads no point."""
import os
import sys

from paraview.simple import *  # noqa: F401,F403

LoadPlugin(os.environ["URBANMESH_PLUGIN"], remote=False, ns=globals())
las = os.environ["URBANMESH_INPUT"]
problems = []
readers = []
for path in (las, las[:-4] + ".laz"):
    reader = OpenDataFile(path)
    name = reader.GetXMLName() if reader is not None else None
    if name != "UrbanMeshLASReader":
        problems.append("%s was opened by %s, not UrbanMeshLASReader" % (path, name))
        continue
    reader.UpdatePipeline()
    points = reader.GetDataInformation().GetNumberOfPoints()
    print("%s: %d points through %s" % (path, points, name))
    if points == 0:
        problems.append("%s: no point read" % path)
    readers.append(reader)
if problems or len(readers) != 2:
    print("GuiOpenLas: " + "; ".join(problems))
    sys.stdout.flush()
    os._exit(1)
if readers[0].GetDataInformation().GetNumberOfPoints() != \
        readers[1].GetDataInformation().GetNumberOfPoints():
    print("GuiOpenLas: the .las and the .laz give different point counts")
    sys.stdout.flush()
    os._exit(1)

view = GetActiveViewOrCreate("RenderView")
display = Show(readers[0], view)
ColorBy(display, ("POINTS", "Intensity"))
display.SetRepresentationType("Points")
display.PointSize = 3
view.ViewSize = [800, 600]
view.ResetCamera()
Render(view)
SaveScreenshot(os.environ["URBANMESH_SHOT"], view, ImageResolution=[800, 600])
sys.stdout.flush()
os._exit(0)
