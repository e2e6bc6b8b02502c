"""What a ParaView user gets from Feature Preserving Decimate with the XML defaults is the
default mode (Lindstrom-Turk with lazy updates, Feature Penalty Lines, free line ends): the
proxy's output equals, point for point and face for face, the wrapped VTK class configured
explicitly that way, and differs from the thesis' mode (Garland-Heckbert + Additive). Checked on
a real scan through Poisson Surface and Structure Tensor Features (lines from IsFeature), and on
the Poisson surface alone (no IsFeature: no lines, the plain cost)."""
import argparse
import sys

from paraview.simple import *  # noqa: F401,F403
from paraview import servermanager as sm

parser = argparse.ArgumentParser()
parser.add_argument("--plugin", required=True)
parser.add_argument("--input", required=True)
args = parser.parse_args()
LoadPlugin(args.plugin, remote=False, ns=globals())
import urbanmesh  # noqa: E402  (the wrapped classes, on PYTHONPATH)
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402

failures = []


def check(cond, what):
    print(("ok     " if cond else "FAILED ") + what)
    if not cond:
        failures.append(what)


def same_mesh(a, b):
    if a.GetNumberOfPoints() != b.GetNumberOfPoints() or a.GetNumberOfPolys() != b.GetNumberOfPolys():
        return False
    for i in range(a.GetNumberOfPoints()):
        if a.GetPoint(i) != b.GetPoint(i):
            return False
    ca, cb = a.GetPolys().GetConnectivityArray(), b.GetPolys().GetConnectivityArray()
    return all(ca.GetValue(i) == cb.GetValue(i) for i in range(ca.GetNumberOfValues()))


def explicit(mesh, cost, penalty, lock_ends):
    d = urbanmesh.vtkFeaturePreservingDecimate()
    d.SetInputData(mesh)
    d.SetTargetReduction(0.95)
    d.SetCostFunction(cost)
    d.SetFeaturePenalty(penalty)
    d.SetLockLineEnds(lock_ends)
    d.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "IsFeature")
    d.Update()
    return d


V = urbanmesh.vtkFeaturePreservingDecimate
scan = PLYReader(FileNames=[args.input])
surface = PoissonSurface(Input=scan, Depth=7, TrimDistance=1.5)
features = StructureTensorFeatures(Input=surface)
features.UpdatePipeline()  # before the decimator is made, as the GUI does
for what, source in (("with IsFeature", features), ("without IsFeature", surface)):
    proxy = FeaturePreservingDecimate(Input=source, TargetReduction=0.95)
    for name, want in (("CostFunction", V.LINDSTROM_TURK_LAZY), ("FeaturePenalty", V.LINES),
                       ("LockLineEnds", 0)):
        got = sm.vtkSMPropertyHelper(proxy.SMProxy, name).GetAsInt()
        check(got == want, "%s: %s default %d (got %d)" % (what, name, want, got))
    proxy.UpdatePipeline()
    out = sm.Fetch(proxy)
    mesh = sm.Fetch(source)
    check(out.GetNumberOfPolys() > 0 and
          abs(out.GetNumberOfPolys() - 0.05 * mesh.GetNumberOfPolys()) <= 0.01 * 0.05 * mesh.GetNumberOfPolys() + 2,
          "%s: %d of %d faces (5%%)" % (what, out.GetNumberOfPolys(), mesh.GetNumberOfPolys()))
    mode = explicit(mesh, V.LINDSTROM_TURK_LAZY, V.LINES, 0)
    thesis = explicit(mesh, V.GARLAND_HECKBERT, V.ADDITIVE, 1)
    check(same_mesh(out, mode.GetOutput()),
          "%s: the proxy's output is LT lazy + Lines + free ends (%d feature edges)" % (
              what, mode.GetNumberOfFeatureEdges()))
    if what == "with IsFeature":
        check(mode.GetNumberOfFeatureEdges() > 0, "%s: feature lines found" % what)
        check(not same_mesh(out, thesis.GetOutput()),
              "%s: and not Garland-Heckbert + Additive" % what)
    else:
        check(thesis.GetOutput().GetNumberOfPolys() == 0,
              "%s: Additive reports the missing mask (empty output)" % what)
    Delete(proxy)
if failures:
    print("%d failed" % len(failures))
    sys.exit(1)
print("PASSED")
