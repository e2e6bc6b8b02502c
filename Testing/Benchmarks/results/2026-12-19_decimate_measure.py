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
import time

from vtkmodules.vtkCommonDataModel import vtkDataObject
from vtkmodules.vtkFiltersCore import vtkQuadricDecimation

HERE = os.path.dirname(os.path.abspath(__file__))


# The options, the cached reconstruction, the CGAL LT outputs and the table row (mean,
# feat-mean, crease recall) are the crease script's (its superset of this one's, same
# definitions), loaded by path since the dated names are no module names.
_spec = importlib.util.spec_from_file_location(
    "crease_measure", os.path.join(HERE, "2026-12-20_crease_measure.py"))
_crease = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_crease)
add_common_args, scan_input, print_scan_header, cgal_lt, print_row = (
    _crease.add_common_args, _crease.scan_input, _crease.print_scan_header, _crease.cgal_lt,
    _crease.print_row)


def main():
    ap = argparse.ArgumentParser()
    add_common_args(ap, "/tmp/um_lines_measure",
                    ["ltm", "ltm-lines", "lines", "qem", "vtkqd", "lt"])
    ap.add_argument("--free-ends", action="store_true", help="LockLineEnds off")
    args = ap.parse_args()
    import urbanmesh

    os.makedirs(args.work, exist_ok=True)
    for scan in args.scans:
        s = scan_input(scan, args)
        mesh, faces0 = s.mesh, s.faces0
        print_scan_header(s)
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
                    out = cgal_lt(s, budget, target, args)
                    if out is None:
                        continue
                    extra = ""
                print_row(method, budget, s, out, extra, args)


if __name__ == "__main__":
    main()
