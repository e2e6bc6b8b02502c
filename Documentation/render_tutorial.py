"""Renders the pictures of Documentation/Tutorial.md and prints the figures quoted there.

    xvfb-run -a pvbatch Documentation/render_tutorial.py \
        --plugin <build>/lib/paraview-5.11/plugins/UrbanMesh/UrbanMesh.so \
        --input ../shared/data/city3d/ahn3_00303.ply --out Documentation/images

Stages (one PNG each, 800x600 by default):
  01_point_cloud.png      the scan, coloured by height
  02_poisson_surface.png  PoissonSurface (trimmed), grey shading
  03_feature_classes.png  StructureTensorFeatures: FeatureClass on the surface
  04_decimated.png        FeaturePreservingDecimate, with its triangle edges
  05_distance.png         HausdorffCompare: the reference surface coloured by Distance
Every figure printed (counts, thresholds, distances, times) is also written to
<out>/figures.txt, so the tutorial text can quote a file rather than a terminal.
"""
import argparse
import math
import os
import sys
import time

import paraview.simple

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--plugin", required=True, help="path of UrbanMesh.so")
parser.add_argument("--input", required=True, help="point cloud (PLY with or without normals)")
parser.add_argument("--out", required=True, help="folder for the PNGs and figures.txt")
parser.add_argument("--depth", type=int, default=9, help="PoissonSurface Depth")
parser.add_argument("--trim", type=float, default=1.0, help="PoissonSurface TrimDistance (input units)")
parser.add_argument("--scales", default="2,3,4",
                    help="StructureTensorFeatures Scales (comma-separated, units of the mean spacing)")
parser.add_argument("--target", type=float, default=0.9, help="FeaturePreservingDecimate TargetReduction")
parser.add_argument("--width", type=int, default=800)
parser.add_argument("--height", type=int, default=600)
parser.add_argument("--azimuth", type=float, default=-35.0, help="camera azimuth (degrees)")
parser.add_argument("--elevation", type=float, default=40.0, help="camera elevation (degrees)")
parser.add_argument("--zoom", type=float, default=1.35, help="camera dolly after fitting")
args = parser.parse_args()

os.makedirs(args.out, exist_ok=True)
LoadPlugin(args.plugin, remote=False, ns=globals())
paraview.simple._DisableFirstRenderCameraReset()  # the camera is placed explicitly

lines = []


def report(text):
    print(text)
    sys.stdout.flush()
    lines.append(text)


def timed(proxy):
    start = time.time()
    proxy.UpdatePipeline()
    return time.time() - start


report("input: %s" % args.input)

# ------------------------------------------------------------------ stage 1: the point cloud
scan = PLYReader(FileNames=[args.input])
scan.UpdatePipeline()
cloud = sm.Fetch(scan)
bounds = cloud.GetBounds()
report("points: %d; bounds x %.2f..%.2f, y %.2f..%.2f, z %.2f..%.2f" % (
    cloud.GetNumberOfPoints(), *bounds))
has_normals = cloud.GetPointData().GetNormals() is not None
report("input normals: %s" % ("yes" if has_normals else "no"))

# A PLY point cloud has no cells, and ParaView draws only cells: give every point a vertex.
vertices = MaskPoints(Input=scan, OnRatio=1, MaximumNumberofPoints=2 ** 30, RandomSampling=0,
                      GenerateVertices=1, SingleVertexPerCell=1)
height = Calculator(Input=vertices, ResultArrayName="Height", Function="coordsZ")

view = CreateView("RenderView")
view.ViewSize = [args.width, args.height]
view.Background = [1.0, 1.0, 1.0]
try:
    view.UseColorPaletteForBackground = 0  # ParaView >= 5.10
except AttributeError:
    pass
view.OrientationAxesVisibility = 0
SetActiveView(view)

center = [(bounds[0] + bounds[1]) / 2, (bounds[2] + bounds[3]) / 2, (bounds[4] + bounds[5]) / 2]
diag = math.sqrt((bounds[1] - bounds[0]) ** 2 + (bounds[3] - bounds[2]) ** 2 + (bounds[5] - bounds[4]) ** 2)


def place_camera():
    az = math.radians(args.azimuth)
    el = math.radians(args.elevation)
    direction = [math.cos(el) * math.sin(az), -math.cos(el) * math.cos(az), math.sin(el)]
    # Distance at which the bounding sphere fills the 30 degree view angle, then the zoom.
    distance = 0.5 * diag / math.tan(math.radians(15.0)) / args.zoom
    view.CameraFocalPoint = center
    view.CameraPosition = [center[i] + distance * direction[i] for i in range(3)]
    view.CameraViewUp = [0.0, 0.0, 1.0]
    view.CameraViewAngle = 30.0
    view.CameraParallelProjection = 0


def screenshot(name):
    place_camera()
    Render(view)
    path = os.path.join(args.out, name)
    SaveScreenshot(path, view, ImageResolution=[args.width, args.height], CompressionLevel="9")
    try:  # a 256-colour palette makes the PNGs about 3x smaller
        from PIL import Image
        Image.open(path).convert("RGB").quantize(256).save(path, optimize=True)
    except ImportError:
        pass
    report("wrote %s (%d bytes)" % (path, os.path.getsize(path)))


def hide_all():
    for source in GetSources().values():
        Hide(source, view)
    HideScalarBarIfNotNeeded(GetColorTransferFunction("Height"), view)


def scalar_bar(lut, title):
    bar = GetScalarBar(lut, view)
    bar.Title = title
    bar.ComponentTitle = ""
    bar.TitleColor = [0.1, 0.1, 0.1]
    bar.LabelColor = [0.1, 0.1, 0.1]
    bar.HorizontalTitle = 1
    bar.WindowLocation = "Any Location"
    bar.Position = [0.86, 0.52]
    bar.ScalarBarLength = 0.4
    bar.Visibility = 1
    return bar


d = Show(height, view)
d.SetRepresentationType("Points")
d.PointSize = 2.0
ColorBy(d, ("POINTS", "Height"))
height_lut = GetColorTransferFunction("Height")
height_lut.ApplyPreset("Viridis (matplotlib)", True)
d.RescaleTransferFunctionToDataRange(True, False)
scalar_bar(height_lut, "Height (m)")
place_camera()
screenshot("01_point_cloud.png")
GetScalarBar(height_lut, view).Visibility = 0
Hide(height, view)

# -------------------------------------------------------------- stage 2: the Poisson surface
surface = PoissonSurface(Input=scan, Depth=args.depth, TrimDistance=args.trim)
report("PoissonSurface: Depth %d, TrimDistance %g, other properties at their defaults" % (
    args.depth, args.trim))
t = timed(surface)
mesh = sm.Fetch(surface)
report("Poisson surface: %d vertices, %d faces (%.1f s)" % (
    mesh.GetNumberOfPoints(), mesh.GetNumberOfPolys(), t))

# The untrimmed surface, for the count of what trimming removes.
untrimmed = PoissonSurface(Input=scan, Depth=args.depth, TrimDistance=0.0)
untrimmed.UpdatePipeline()
whole = sm.Fetch(untrimmed)
report("untrimmed Poisson surface: %d vertices, %d faces" % (
    whole.GetNumberOfPoints(), whole.GetNumberOfPolys()))
Delete(untrimmed)
del whole

d = Show(surface, view)
d.SetRepresentationType("Surface")
d.ColorArrayName = ["POINTS", ""]
d.DiffuseColor = [0.85, 0.85, 0.82]
d.AmbientColor = [0.85, 0.85, 0.82]
d.Specular = 0.1
screenshot("02_poisson_surface.png")
Hide(surface, view)

# ---------------------------------------------------------- stage 3: structure tensor features
scales = [float(s) for s in args.scales.split(",")]
features = StructureTensorFeatures(Input=surface, Scales=scales)
report("StructureTensorFeatures: Scales %s, other properties at their defaults" % scales)
t = timed(features)
fdata = sm.Fetch(features)
pd = fdata.GetPointData()
classes = pd.GetArray("FeatureClass")
counts = [0, 0, 0, 0]
for i in range(classes.GetNumberOfTuples()):
    counts[int(classes.GetValue(i))] += 1
fd = fdata.GetFieldData()


def field(name):
    a = fd.GetArray(name)
    return a.GetValue(0) if a is not None else float("nan")


report("features: %d of %d vertices (boundary %d, edge %d, corner %d) (%.1f s)" % (
    counts[1] + counts[2] + counts[3], fdata.GetNumberOfPoints(), counts[1], counts[2], counts[3], t))
report("MeanSpacing %.4g, GradientThreshold used %.4g, ResponseThreshold used %.4g" % (
    field("MeanSpacing"), field("GradientThreshold"), field("ResponseThreshold")))

d = Show(features, view)
d.SetRepresentationType("Surface")
ColorBy(d, ("POINTS", "FeatureClass"))
class_lut = GetColorTransferFunction("FeatureClass")
class_lut.InterpretValuesAsCategories = 1
class_lut.AnnotationsInitialized = 1
class_lut.Annotations = ["0", "none", "1", "boundary", "2", "edge", "3", "corner"]
class_lut.IndexedColors = [0.85, 0.85, 0.82,
                           0.12, 0.47, 0.90,
                           1.00, 0.55, 0.00,
                           0.85, 0.10, 0.10]
d.InterpolateScalarsBeforeMapping = 1
bar = scalar_bar(class_lut, "FeatureClass")
screenshot("03_feature_classes.png")
bar.Visibility = 0
Hide(features, view)

# -------------------------------------------------------------------- stage 4: the decimation
# FeatureMask and LockedArray are set explicitly: the plugin's XML defaults for them are not
# reliable (see the note in Tutorial.md).
decimated = FeaturePreservingDecimate(Input=features, TargetReduction=args.target,
                                      FeatureMask=["POINTS", "IsFeature"], LockedArray="(none)")
report("FeaturePreservingDecimate: TargetReduction %g, FeatureMask IsFeature, LockedArray (none), "
       "other properties at their defaults" % args.target)
t = timed(decimated)
ddata = sm.Fetch(decimated)
report("decimated: %d vertices, %d faces (%.1f s)" % (
    ddata.GetNumberOfPoints(), ddata.GetNumberOfPolys(), t))
mask = ddata.GetPointData().GetArray("IsFeature")
if mask is not None:
    kept = sum(1 for i in range(mask.GetNumberOfTuples()) if mask.GetValue(i) != 0)
    report("decimated vertices with IsFeature != 0: %d" % kept)

d = Show(decimated, view)
d.SetRepresentationType("Surface With Edges")
ColorBy(d, ("POINTS", "FeatureClass"))
d.InterpolateScalarsBeforeMapping = 1
d.EdgeColor = [0.15, 0.15, 0.15]
d.LineWidth = 1.0
bar = scalar_bar(class_lut, "FeatureClass")
screenshot("04_decimated.png")
bar.Visibility = 0
Hide(decimated, view)

# ------------------------------------------------------------------- stage 5: the comparison
# The reference is the features output: the same surface as PoissonSurface's, with IsFeature,
# so that the distances can also be split into feature and non-feature vertices.


def compare_stats(compared, label):
    comp = HausdorffCompare(Reference=features, Compared=compared)
    t = timed(comp)
    stats = sm.Fetch(comp, idx=2)

    def column(name):
        c = stats.GetColumnByName(name)
        return c.GetValue(0) if c is not None else float("nan")

    report("%s (%.1f s): reference faces %d, compared faces %d, compression ratio %.4f" % (
        label, t, column("ReferenceFaces"), column("ComparedFaces"), column("CompressionRatio")))
    for direction in ("ReferenceToCompared", "ComparedToReference"):
        report("  %s: samples %d, mean %.4g, RMS %.4g, max %.4g (max / diagonal %.3g)" % (
            direction, column(direction + "_Samples"), column(direction + "_Mean"),
            column(direction + "_RMS"), column(direction + "_Max"), column(direction + "_MaxRelative")))
    report("  Hausdorff %.4g, reference diagonal %.4g" % (column("Hausdorff"), column("ReferenceDiagonal")))
    ref = sm.Fetch(comp, idx=0).GetPointData()
    dist, isf = ref.GetArray("Distance"), ref.GetArray("IsFeature")
    groups = {0: [], 1: []}
    for i in range(dist.GetNumberOfTuples()):
        groups[1 if isf.GetValue(i) else 0].append(dist.GetValue(i))
    # Feature vertices of the reference that are still vertices (same position) of the output.
    out_points = sm.Fetch(compared).GetPoints()
    kept = set(out_points.GetPoint(i) for i in range(out_points.GetNumberOfPoints()))
    ref_points = sm.Fetch(comp, idx=0).GetPoints()
    nfeat = sum(1 for i in range(isf.GetNumberOfTuples()) if isf.GetValue(i))
    survived = sum(1 for i in range(isf.GetNumberOfTuples())
                   if isf.GetValue(i) and ref_points.GetPoint(i) in kept)
    report("  reference feature vertices kept as output vertices: %d of %d" % (survived, nfeat))
    for key, name in ((1, "feature"), (0, "non-feature")):
        v = groups[key]
        if v:
            report("  reference %s vertices (%d): mean %.4g, RMS %.4g, max %.4g" % (
                name, len(v), sum(v) / len(v), math.sqrt(sum(x * x for x in v) / len(v)), max(v)))
    return comp


report("HausdorffCompare: Direction Symmetric, vertices only (defaults)")
compare = compare_stats(decimated, "compare, defaults (Lindstrom-Turk lazy, Feature Penalty Lines)")

# Plain QEM on the same mesh and face target, for comparison (no picture).
plain = FeaturePreservingDecimate(Input=features, TargetReduction=args.target,
                                  CostFunction="Garland-Heckbert (quadrics)",
                                  FeaturePenalty="None (plain QEM)", LockedArray="(none)")
plain.UpdatePipeline()
compare_plain = compare_stats(plain, "compare, FeaturePenalty None (plain QEM)")

reference = OutputPort(compare, 0)
d = Show(reference, view)
d.SetRepresentationType("Surface")
ColorBy(d, ("POINTS", "Distance"))
dist_lut = GetColorTransferFunction("Distance")
dist_lut.ApplyPreset("Inferno (matplotlib)", True)
# The range: 0 .. the 99th percentile of the vertex distances, so that the few largest do
# not wash the picture out; the max is in figures.txt.
dist = sm.Fetch(compare, idx=0).GetPointData().GetArray("Distance")
values = sorted(dist.GetValue(i) for i in range(dist.GetNumberOfTuples()))
p99 = values[min(len(values) - 1, int(0.99 * len(values)))] if values else 1.0
dist_lut.RescaleTransferFunction(0.0, max(p99, 1e-9))
report("  colour range of 05_distance.png: 0 .. %.4g (99th percentile of the vertex distances)" % p99)
scalar_bar(dist_lut, "Distance (m)")
screenshot("05_distance.png")

with open(os.path.join(args.out, "figures.txt"), "w") as out:
    out.write("# printed by Documentation/render_tutorial.py\n")
    out.write("\n".join(lines) + "\n")
