#!/usr/bin/env pvpython
"""Benchmark (not a test): plain QEM of vtkFeaturePreservingDecimate at small budgets (issue 16
step 0) against vtkQuadricDecimation and CGAL Lindstrom-Turk, on the trimmed reconstructions of
every shared scan.

For every scan (default: every *.ply in ../shared/data/city3d/) the trimmed mesh is rebuilt
exactly as Examples/Evaluation/evaluate.py does (its reconstruct(): vtkPoissonSurface with the
depth and TrimDistance chosen from the scan's spacing, then vtkStructureTensorFeatures) and
cached in --cache (default /tmp/urbanmesh-smallbudget); a PLY that already holds faces (e.g.
../shared/data/meshes/*.ply) is decimated as it is. Then, for every budget (default 5%, 3%,
1% of the input faces):
  um      vtkFeaturePreservingDecimate, FeaturePenalty NONE, TargetNumberOfFaces = budget
          (plus every --variant: the same with other settings, see below)
  vtkQD   vtkQuadricDecimation (defaults); TargetReduction corrected (secant steps, up to 6
          runs) until the output is within 1% of the face budget
  cgalLT  Testing/Benchmarks' cgal_decimate lt (when found or --cgal), budget corrected like
          evaluate.py does (within 0.5%)
and prints the faces reached and the mean / max distance of the input's vertices to the output
(vtkHausdorffCompare ReferenceToCompared, exact point-triangle), and um / vtkQD of the means.
A run whose faces are more than 1% off the budget is flagged "MISSED".

Variants: --variant 'name:Setter=value,Setter=value' adds a run of vtkFeaturePreservingDecimate
(FeaturePenalty NONE) with each Set<Setter>(value) called, e.g.
  --variant 'bw1:BoundaryWeight=1' --variant 'nobc:BoundaryConstraints=0'
  --variant 'noq:MinimumTriangleQuality=0' --variant 'aw1:AreaWeighting=1'
When a um run stops above its target, the output's pieces, closed pieces, handles and the
estimated face floor of that topology (the filter's ...AtStop getters) are printed too.

  PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
    pvpython Testing/Benchmarks/bench_small_budget.py [scans] [--budgets 0.05 0.03 0.01] \\
    [--methods um vtkQD cgalLT] [--variant ...] [--cgal <build>/bin/cgal_decimate] [--out r.md]
"""
import argparse
import glob
import math
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
EVAL_DIR = os.path.normpath(os.path.join(HERE, "..", "..", "Examples", "Evaluation"))
sys.path.insert(0, EVAL_DIR)
import evaluate  # noqa: E402  (reconstruct(), run_cgal_budget(), find_cgal(): the same steps)
from um_vtk_io import read_vtp  # noqa: E402


def log(*a):
    print(*a, flush=True)


def write_vtp(mesh, path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    w = vtkXMLPolyDataWriter()
    w.SetInputData(mesh)
    w.SetFileName(path)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    if w.Write() != 1:
        raise RuntimeError("cannot write " + path)


def ply_has_faces(path):
    """True when the PLY header declares faces (a ready mesh such as ../shared/data/meshes/)."""
    with open(path, "rb") as f:
        head = f.read(4096).split(b"end_header")[0]
    for line in head.splitlines():
        w = line.split()
        if len(w) == 3 and w[0] == b"element" and w[1] == b"face":
            return int(w[2]) > 0
    return False


def trimmed_mesh(scan, args):
    """The evaluation's trimmed reconstruction of `scan`, cached as <cache>/<name>.vtp/.ply; a PLY
    that already holds faces is used as it is."""
    name = os.path.splitext(os.path.basename(scan))[0]
    if ply_has_faces(scan):
        return name, evaluate.read_ply(scan), scan
    vtp = os.path.join(args.cache, name + ".vtp")
    ply = os.path.join(args.cache, name + ".ply")
    if not (os.path.isfile(vtp) and os.path.isfile(ply)):
        os.makedirs(args.cache, exist_ok=True)
        ns = argparse.Namespace(depth=0, trim_factor=2.5, threads=args.threads)
        mesh, _ = evaluate.reconstruct(scan, ns)
        write_vtp(mesh, vtp + ".tmp")
        os.replace(vtp + ".tmp", vtp)
        evaluate.write_geometry_ply(mesh, ply + ".tmp.ply")
        os.replace(ply + ".tmp.ply", ply)
    return name, read_vtp(vtp), ply


def components(mesh):
    """Number of connected components (by points) and the face counts of the smallest ones."""
    from vtkmodules.vtkFiltersCore import vtkPolyDataConnectivityFilter

    c = vtkPolyDataConnectivityFilter()
    c.SetInputData(mesh)
    c.SetExtractionModeToAllRegions()
    c.Update()
    n = c.GetNumberOfExtractedRegions()
    sizes = c.GetRegionSizes()  # points per region
    return n, sorted(sizes.GetValue(i) for i in range(n))


def boundary_edges(mesh):
    from vtkmodules.vtkFiltersCore import vtkFeatureEdges

    fe = vtkFeatureEdges()
    fe.SetInputData(mesh)
    fe.BoundaryEdgesOn()
    fe.FeatureEdgesOff()
    fe.NonManifoldEdgesOff()
    fe.ManifoldEdgesOff()
    fe.Update()
    return fe.GetOutput().GetNumberOfLines()


def distance(reference, compared, threads):
    import urbanmesh

    c = urbanmesh.vtkHausdorffCompare()
    c.SetReferenceData(reference)
    c.SetComparedData(compared)
    c.SetDirectionToReferenceToCompared()
    c.SetNumberOfThreads(threads)
    c.Update()
    return c.GetReferenceToComparedMean(), c.GetReferenceToComparedMax(), c.GetReferenceDiagonal()


def parse_variant(text):
    name, _, rest = text.partition(":")
    setters = []
    for item in filter(None, rest.split(",")):
        k, _, v = item.partition("=")
        try:
            val = int(v)
        except ValueError:
            val = float(v)
        setters.append((k.strip(), val))
    return name, setters


def run_um(mesh, target, setters, threads):
    import urbanmesh
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    d = urbanmesh.vtkFeaturePreservingDecimate()
    d.SetInputData(mesh)
    d.SetFeaturePenaltyToNone()
    d.SetCostFunctionToGarlandHeckbert()  # plain QEM, as measured in results/ (a setter may change it)
    d.SetTargetNumberOfFaces(target)
    d.SetNumberOfThreads(threads)
    d.GlobalWarningDisplayOff()  # the target-not-reached warning: its figures are printed
    for k, v in setters:
        getattr(d, "Set" + k)(v)
    t0 = time.perf_counter()
    d.Update()
    sec = time.perf_counter() - t0
    out = vtkPolyData()
    out.ShallowCopy(d.GetOutput())
    extra = {}
    if d.GetCutHandles():
        extra["HandleCuts"] = d.GetNumberOfHandleCuts()
    if d.GetTargetNotReached():  # what the topology checks keep (the filter also warns)
        for g in ("NumberOfComponentsAtStop", "NumberOfClosedComponentsAtStop",
                  "NumberOfHandlesAtStop", "TopologyFaceFloor"):
            extra[g] = getattr(d, "Get" + g)()
    return out, sec, extra


def run_vtkqd(mesh, target):
    """vtkQuadricDecimation with TargetReduction corrected until within 1% of `target`."""
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkFiltersCore import vtkQuadricDecimation

    f0 = mesh.GetNumberOfPolys()
    red, prev, out, sec = 1.0 - float(target) / f0, None, None, 0.0
    for _ in range(6):
        q = vtkQuadricDecimation()
        q.SetInputData(mesh)
        q.SetTargetReduction(min(max(red, 0.0), 0.999999))
        t0 = time.perf_counter()
        q.Update()
        sec = time.perf_counter() - t0
        out = vtkPolyData()
        out.ShallowCopy(q.GetOutput())
        faces = out.GetNumberOfPolys()
        if abs(faces - target) <= 0.01 * target:
            break
        if prev is not None and prev[1] == faces and red > prev[0]:
            break  # it stops there whatever the reduction asked (its queue ends on poor placements)
        slope = -f0  # faces per unit of reduction
        if prev is not None and prev[0] != red and prev[1] != faces:
            slope = (faces - prev[1]) / (red - prev[0])
        prev = (red, faces)
        red = red - (faces - target) / slope
    return out, sec, {}


def run_cgal(binary, ply, target, tmpdir):
    out_ply = os.path.join(tmpdir, "cgal_lt_out.ply")
    res = evaluate.run_cgal_budget(binary, "lt", ply, out_ply, target)
    return evaluate.read_ply(out_ply), res["seconds"], {}


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("inputs", nargs="*", help="scans (.ply) or folders; default: every *.ply in "
                   + evaluate.DEFAULT_DATA)
    p.add_argument("--budgets", type=float, nargs="+", default=[0.05, 0.03, 0.01])
    p.add_argument("--methods", nargs="+", default=["um", "vtkQD", "cgalLT"],
                   choices=["um", "vtkQD", "cgalLT"])
    p.add_argument("--variant", action="append", default=[],
                   help="name:Setter=value,... extra vtkFeaturePreservingDecimate run")
    p.add_argument("--cache", default="/tmp/urbanmesh-smallbudget")
    p.add_argument("--cgal", help="cgal_decimate binary (default: searched in the build tree)")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--out", help="also write the Markdown table here")
    args = p.parse_args(argv)

    scans = []
    for x in args.inputs or [evaluate.DEFAULT_DATA]:
        scans += sorted(glob.glob(os.path.join(x, "*.ply"))) if os.path.isdir(x) else [x]
    cgal = None
    if "cgalLT" in args.methods:
        cgal = evaluate.find_cgal(argparse.Namespace(cgal=args.cgal, build_dir=None))
        if not cgal:
            log("cgal_decimate not found: cgalLT skipped")
    runs = []  # (label, kind, setters)
    if "um" in args.methods:
        runs.append(("um", "um", []))
    runs += [(n, "um", s) for n, s in map(parse_variant, args.variant)]
    if "vtkQD" in args.methods:
        runs.append(("vtkQD", "vtkqd", []))
    if cgal:
        runs.append(("cgalLT", "cgal", []))

    table = ["| scan | faces | budget | method | faces out | off budget | mean (m) | max (m) | "
             "mean / vtkQD | time (s) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for scan in scans:
        name, mesh, ply = trimmed_mesh(scan, args)
        f0 = mesh.GetNumberOfPolys()
        ncomp, sizes = components(mesh)
        log("== %s: %d vertices, %d faces, %d boundary edges, %d components (smallest %s "
            "points)" % (name, mesh.GetNumberOfPoints(), f0, boundary_edges(mesh), ncomp,
                         sizes[:8]))
        for budget in args.budgets:
            target = int(round(budget * f0))
            res = {}
            for label, kind, setters in runs:
                if kind == "um":
                    out, sec, extra = run_um(mesh, target, setters, args.threads)
                elif kind == "vtkqd":
                    out, sec, extra = run_vtkqd(mesh, target)
                else:
                    out, sec, extra = run_cgal(cgal, ply, target, args.cache)
                mean, mx, diag = distance(mesh, out, args.threads)
                faces = out.GetNumberOfPolys()
                res[label] = (faces, mean, mx, sec, extra)
            qd = res.get("vtkQD")
            for label, _, _ in runs:
                faces, mean, mx, sec, extra = res[label]
                off = 100.0 * (faces - target) / max(target, 1)
                ratio = mean / qd[1] if qd and qd[1] > 0 else float("nan")
                flag = "" if abs(off) <= 1.0 else " MISSED"
                log("  %-5g %-10s faces %7d (target %7d, %+6.2f%%%s) mean %.5f max %.4f "
                    "mean/vtkQD %.3f  %.2f s %s" % (budget, label, faces, target, off, flag, mean,
                                                    mx, ratio, sec,
                                                    " ".join("%s=%s" % kv for kv in extra.items())))
                table.append("| %s | %d | %g%% | %s | %d | %+.2f%%%s | %.5f | %.4f | %.3f | %.2f |" % (
                    name, f0, 100 * budget, label, faces, off, flag, mean, mx, ratio, sec))
    log("")
    log("\n".join(table))
    if args.out:
        with open(args.out, "w") as f:
            f.write("\n".join(table) + "\n")


if __name__ == "__main__":
    main(sys.argv[1:])
