"""Steering figures for the decimation modes of 19 December 2026 (issue 16 steps 3), not the
official measures (Examples/Evaluation has those). Methods: lines (GH + LINES), qem (GH, NONE),
additive (GH + the thesis' ADDITIVE), ltm / ltl (CostFunction LINDSTROM_TURK / _LAZY, NONE),
ltm-lines / ltl-lines (+ LINES), ltl-additive, ltl-linesfree (LINES with LockLineEnds off),
vtkqd, lt (CGAL; outputs already in --work are reused). Used for
2026-12-19_decimate_lines.md and 2026-12-19_decimate_lt.md.

Reconstructs each scan as Examples/Evaluation/evaluate.py does (trimmed vtkPoissonSurface,
vtkStructureTensorFeatures), then decimates to each budget with LINES (feature edges derived in
the filter from IsFeature and FeatureAngle), plain QEM (NONE), the thesis' ADDITIVE,
vtkQuadricDecimation and CGAL LT, and prints: faces, mean distance input vertices -> output
(% of the diagonal), the IsFeature vertices' mean distance, and a crease recall: input edges
with a dihedral angle above 30 deg, sampled every half spacing, within 0.25 spacing of an
output edge with a dihedral angle above 20 deg (per edge, so Poisson's spread creases count
less than the official measure will).

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
      pvpython 2026-12-19_decimate_measure.py --cgal <build>/bin/cgal_decimate scan.ply ...
"""
import argparse
import importlib.util
import os
import sys
import time


HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "Examples", "Evaluation"))
import evaluate  # noqa: E402

from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkQuadricDecimation  # noqa: E402
from vtkmodules.vtkIOPLY import vtkPLYReader  # noqa: E402


# The mesh arrays, the crease recall and the cached reconstruction are the crease script's (its
# superset of this one's, same definitions), loaded by path since the dated names are no module
# names.
_spec = importlib.util.spec_from_file_location(
    "crease_measure", os.path.join(HERE, "2026-12-20_crease_measure.py"))
_crease = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_crease)
arrays, sharp_edges, sample_edges, crease_recall, load_input = (_crease.arrays,
    _crease.sharp_edges, _crease.sample_edges, _crease.crease_recall, _crease.load_input)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("scans", nargs="+")
    ap.add_argument("--cgal", default="")
    ap.add_argument("--budgets", type=float, nargs="+", default=[0.05, 0.03, 0.01])
    ap.add_argument("--feature-angle", type=float, default=30)
    ap.add_argument("--edge-weight", type=float, default=10)
    ap.add_argument("--min-edges", type=int, default=5)
    ap.add_argument("--free-ends", action="store_true", help="LockLineEnds off")
    ap.add_argument("--work", default="/tmp/um_lines_measure")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--methods", nargs="+",
                    default=["ltm", "ltm-lines", "lines", "qem", "vtkqd", "lt"])
    args = ap.parse_args()
    import urbanmesh

    os.makedirs(args.work, exist_ok=True)
    for scan in args.scans:
        name, mesh, spacing, in_ply = load_input(scan, args)
        faces0 = mesh.GetNumberOfPolys()
        is_feature = vtk_to_numpy(mesh.GetPointData().GetArray("IsFeature")) != 0
        in_pts, in_tris = arrays(mesh)
        print("== %s: %d faces, %d feature vertices, spacing %.4f" % (
            name, faces0, int(is_feature.sum()), spacing), flush=True)
        for budget in args.budgets:
            target = int(round(budget * faces0))
            for method in args.methods:
                if method in ("lines", "qem", "additive", "ltm", "ltm-lines", "ltl", "ltl-lines",
                              "ltl-additive", "ltl-linesfree"):
                    d = urbanmesh.vtkFeaturePreservingDecimate()
                    d.SetInputData(mesh)
                    d.SetTargetNumberOfFaces(target)
                    d.SetNumberOfThreads(args.threads)
                    d.SetInputArrayToProcess(
                        0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "IsFeature")
                    # Every cost set explicitly: the filter's default became LT lazy on 20 Dec.
                    d.SetCostFunctionToGarlandHeckbert()
                    if method.startswith("ltm"):
                        d.SetCostFunctionToLindstromTurk()
                    if method.startswith("ltl"):
                        d.SetCostFunctionToLindstromTurkLazy()
                    if method in ("lines", "ltm-lines", "ltl-lines", "ltl-linesfree"):
                        d.SetFeaturePenaltyToLines()
                        d.SetFeatureAngle(args.feature_angle)
                        d.SetFeatureEdgeWeight(args.edge_weight)
                        d.SetMinimumLineEdges(args.min_edges)
                        d.SetLockLineEnds(not args.free_ends and method != "ltl-linesfree")
                    elif method in ("qem", "ltm", "ltl"):
                        d.SetFeaturePenaltyToNone()
                    else:
                        d.SetFeaturePenaltyToAdditive()
                    t0 = time.perf_counter()
                    d.Update()
                    extra_t = " %.2f s" % (time.perf_counter() - t0)
                    out = d.GetOutput()
                    extra = extra_t + (" edges %d corners %d" % (d.GetNumberOfFeatureEdges(),
                                                       d.GetNumberOfLineCorners())
                             if "lines" in method else "")
                elif method == "vtkqd":
                    d = vtkQuadricDecimation()
                    d.SetInputData(mesh)
                    d.SetTargetReduction(1.0 - float(target) / faces0)
                    d.Update()
                    out = d.GetOutput()
                    extra = ""
                else:
                    if not args.cgal:
                        continue
                    out_ply = os.path.join(args.work, "%s_lt_%g.ply" % (name, budget))
                    if not os.path.exists(out_ply):
                        evaluate.run_cgal_budget(args.cgal, "lt", in_ply, out_ply, target)
                    r = vtkPLYReader()
                    r.SetFileName(out_ply)
                    r.Update()
                    out = r.GetOutput()
                    extra = ""
                m = evaluate.compare(mesh, is_feature, 0.5 * spacing, out, args.threads)
                c = urbanmesh.vtkHausdorffCompare()
                c.SetReferenceData(mesh)
                c.SetComparedData(out)
                c.SetDirectionToReferenceToCompared()
                c.SetNumberOfThreads(args.threads)
                c.Update()
                dist = vtk_to_numpy(c.GetOutput(0).GetPointData().GetArray("Distance"))
                diag = m["diag"]
                recall, nsamp = crease_recall(in_pts, in_tris, out, spacing)
                print("%-8s %4.1f%% faces %7d  mean %.5f%%  feat-mean %.5f%%  crease %.3f (%d "
                      "samples)%s" % (method, 100 * budget, out.GetNumberOfPolys(),
                                      100 * dist.mean() / diag,
                                      100 * dist[is_feature].mean() / diag, recall, nsamp,
                                      extra), flush=True)


if __name__ == "__main__":
    main()
