"""Picture of feature lines over their mesh (pvbatch, needs a display: xvfb-run -a). Reads the
<scan>_mesh.vtp, <scan>_lines.vtp and <scan>_corners.vtp written by feature_lines_scans.py; draws
the mesh grey, the lines red, the corners blue.

    xvfb-run -a pvbatch render_feature_lines.py MESH.vtp LINES.vtp OUT.png DX,DY,DZ [FX,FY,FZ|-] [ZOOM] [WxH]

DX,DY,DZ: camera offset from the focal point (default focal point: the mesh's centre).
Documentation/images/06_feature_lines.png: ahn3_02533, " -50,-70,70" - 0.9 720x540, then
quantized to 48 colours with PIL.
"""
import sys
from paraview.simple import *
mesh_f, lines_f, out = sys.argv[1:4]
pos = [float(x) for x in sys.argv[4].split(',')]   # camera offset from the focal point
foc = [float(x) for x in sys.argv[5].split(',')] if len(sys.argv) > 5 and sys.argv[5] != '-' else None
zoom = float(sys.argv[6]) if len(sys.argv) > 6 else 1.0
size = [int(x) for x in sys.argv[7].split('x')] if len(sys.argv) > 7 else [900, 700]
mesh = OpenDataFile(mesh_f)
lines = OpenDataFile(lines_f)
v = CreateView('RenderView'); v.ViewSize = size; v.OrientationAxesVisibility = 0
v.UseColorPaletteForBackground = 0
v.Background = [1, 1, 1]
d = Show(mesh, v); d.ColorArrayName = ['POINTS', '']; d.DiffuseColor = [0.85, 0.85, 0.85]
dl = Show(lines, v); dl.ColorArrayName = ['POINTS', '']; dl.DiffuseColor = [0.85, 0.05, 0.05]; dl.AmbientColor = [0.85, 0.05, 0.05]; dl.LineWidth = 3
corners = OpenDataFile(lines_f.replace('_lines.vtp', '_corners.vtp'))
dc = Show(corners, v); dc.ColorArrayName = ['POINTS', '']; dc.DiffuseColor = [0.1, 0.2, 0.9]; dc.AmbientColor = [0.1, 0.2, 0.9]
dc.SetRepresentationType('Points'); dc.PointSize = 4
Render(v)
b = mesh.GetDataInformation().GetBounds()
c = foc or [(b[0]+b[1])/2, (b[2]+b[3])/2, (b[4]+b[5])/2]
v.CameraFocalPoint = c
v.CameraPosition = [c[0]+pos[0], c[1]+pos[1], c[2]+pos[2]]
v.CameraViewUp = [0, 0, 1]
cam = GetActiveCamera(); cam.Zoom(zoom)
Render(v)
SaveScreenshot(out, v, ImageResolution=size)
