#!/usr/bin/env pvpython
"""Benchmark (not a test): vtkHausdorffCompare against VTK's vtkHausdorffDistancePointSetFilter.

Builds, with VTK alone, a seed-scale mesh pair from the real scan city3d/ahn3_02533.ply:
  reference = vtkDelaunay2D of the scan's points (2.5D) refined by vtkLoopSubdivisionFilter
              (as many levels as needed to reach >= 1M faces, i.e. within 1-4M faces);
  compared  = vtkQuadricDecimation of the reference to 10% of its faces.
Both are cached as binary PLY under --cache (default /tmp/urbanmesh-bench) so reruns are fast.

Then times, on the same pre-loaded pair (each filter's Update() only, inputs in memory):
  - vtkHausdorffCompare, Direction ReferenceToCompared, vertices only (the figure asked for), and
    Direction Symmetric (the same work as the VTK peer, which always does both directions);
  - vtkHausdorffDistancePointSetFilter, TargetDistanceMethod POINT_TO_CELL (serial by design: one
    loop over A's points, one over B's; vtkCellLocator).
Prints wall times, speed ratios, and the largest difference between the per-point distances of
the reference vertices (absolute and relative to the reference's bounding-box diagonal); with
Symmetric also for the compared vertices.

If the peer is too slow, --peer-subset N times it on a random subset of N reference vertices
(seeded, --seed) given as a point cloud with vertex cells, and extrapolates linearly in the number
of query points from two subset sizes (N/2 and N) to all reference vertices; the estimate leaves
out the peer's B->A loop (so it is a lower bound) and is printed as such.

Run (ParaView flavour, after building the project into /tmp/b-bench):
  VTK_SMP_BACKEND_IN_USE=STDThread PYTHONPATH=/tmp/b-bench/lib/python3/dist-packages \
    LD_LIBRARY_PATH=/tmp/b-bench/lib pvpython Testing/Benchmarks/bench_hausdorff.py
"""
import argparse
import math
import os
import sys
import time

from vtkmodules.vtkCommonCore import vtkPoints, vtkIdList
from vtkmodules.vtkCommonDataModel import vtkPolyData, vtkCellArray
from vtkmodules.vtkFiltersCore import vtkDelaunay2D, vtkQuadricDecimation, vtkCleanPolyData
from vtkmodules.vtkFiltersModeling import vtkLoopSubdivisionFilter, vtkHausdorffDistancePointSetFilter
from vtkmodules.vtkIOPLY import vtkPLYWriter
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
import numpy as np

from um_vtk_io import read_ply

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_SCAN = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "city3d",
                                             "ahn3_02533.ply"))


def log(*a):
    print(*a, flush=True)


def write_ply(pd, path):
    w = vtkPLYWriter()
    tmp = path[:-4] + ".tmp.ply"  # vtkPLYWriter appends .ply to other names
    w.SetFileName(tmp)
    w.SetFileTypeToBinary()
    w.SetInputData(pd)
    if not w.Write():
        raise RuntimeError("cannot write " + path)
    os.replace(tmp, path)


def diag(pd):
    b = pd.GetBounds()
    return math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)


def points_only(pd):
    out = vtkPolyData()
    pts = vtkPoints()
    pts.SetDataTypeToDouble()
    pts.DeepCopy(pd.GetPoints())
    out.SetPoints(pts)
    return out


def prepare(scan, cache, min_faces):
    os.makedirs(cache, exist_ok=True)
    ref_path = os.path.join(cache, "hausdorff_reference.ply")
    cmp_path = os.path.join(cache, "hausdorff_compared.ply")
    if os.path.exists(ref_path) and os.path.exists(cmp_path):
        log("cached pair: %s, %s" % (ref_path, cmp_path))
        return ref_path, cmp_path
    t = time.perf_counter()
    cloud = points_only(read_ply(scan))
    d = vtkDelaunay2D()
    d.SetInputData(cloud)
    d.Update()
    # Delaunay2D keeps every input point; points sharing (x, y) with another (walls) stay
    # unused, which Loop subdivision refuses: drop them (no merging of distinct points).
    c = vtkCleanPolyData()
    c.SetInputConnection(d.GetOutputPort())
    c.PointMergingOff()
    c.Update()
    tri = vtkPolyData()
    tri.ShallowCopy(c.GetOutput())
    log("vtkDelaunay2D: %d points -> %d triangles (%.1f s)"
        % (cloud.GetNumberOfPoints(), tri.GetNumberOfPolys(), time.perf_counter() - t))
    levels = 0
    faces = tri.GetNumberOfPolys()
    while faces < min_faces:
        levels += 1
        faces *= 4
    t = time.perf_counter()
    ref = tri
    if levels:
        loop = vtkLoopSubdivisionFilter()
        loop.SetNumberOfSubdivisions(levels)
        loop.SetInputData(tri)
        loop.Update()
        ref = vtkPolyData()
        ref.ShallowCopy(loop.GetOutput())
    log("vtkLoopSubdivisionFilter: %d level(s) -> %d points, %d triangles (%.1f s)"
        % (levels, ref.GetNumberOfPoints(), ref.GetNumberOfPolys(), time.perf_counter() - t))
    t = time.perf_counter()
    q = vtkQuadricDecimation()
    q.SetTargetReduction(0.9)
    q.SetInputData(ref)
    q.Update()
    cmp_ = vtkPolyData()
    cmp_.ShallowCopy(q.GetOutput())
    log("vtkQuadricDecimation 10%%: %d points, %d triangles (%.1f s)"
        % (cmp_.GetNumberOfPoints(), cmp_.GetNumberOfPolys(), time.perf_counter() - t))
    write_ply(ref, ref_path)
    write_ply(cmp_, cmp_path)
    return ref_path, cmp_path


def subset_cloud(pd, idx):
    pts = vtk_to_numpy(pd.GetPoints().GetData())[idx]
    out = vtkPolyData()
    p = vtkPoints()
    p.SetData(numpy_to_vtk(np.ascontiguousarray(pts, dtype=np.float64), deep=1))
    out.SetPoints(p)
    verts = vtkCellArray()
    n = len(idx)
    conn = np.arange(n, dtype=np.int64)
    offs = np.arange(n + 1, dtype=np.int64)
    from vtkmodules.vtkCommonCore import vtkTypeInt64Array
    verts.SetData(numpy_to_vtk(offs, deep=1, array_type=vtkTypeInt64Array().GetDataType()),
                  numpy_to_vtk(conn, deep=1, array_type=vtkTypeInt64Array().GetDataType()))
    out.SetVerts(verts)
    return out


def run_peer(a, b):
    h = vtkHausdorffDistancePointSetFilter()
    h.SetTargetDistanceMethodToPointToCell()
    h.SetInputData(0, a)
    h.SetInputData(1, b)
    t = time.perf_counter()
    h.Update()
    dt = time.perf_counter() - t
    da = vtk_to_numpy(h.GetOutput(0).GetPointData().GetArray("Distance")).copy()
    db = vtk_to_numpy(h.GetOutput(1).GetPointData().GetArray("Distance")).copy()
    return dt, da, db


def run_um(ref, cmp_, direction, repeats, threads):
    import urbanmesh
    best = None
    for _ in range(repeats):
        f = urbanmesh.vtkHausdorffCompare()
        f.SetReferenceData(ref)
        f.SetComparedData(cmp_)
        f.SetDirection(direction)
        f.SetNumberOfFaceSamples(0)
        f.SetFaceSampleDensity(0.0)
        f.SetNumberOfThreads(threads)
        # Distances only: the VTK peer computes no feature measures (they are timed apart).
        f.ComputeFeatureMeasuresOff()
        t = time.perf_counter()
        f.Update()
        dt = time.perf_counter() - t
        if best is None or dt < best[0]:
            best = (dt, f)
    dt, f = best
    out0 = f.GetOutput(0)
    out1 = f.GetOutput(1)
    d0 = d1 = None
    if out0 is not None and out0.GetPointData().GetArray("Distance") is not None:
        d0 = vtk_to_numpy(out0.GetPointData().GetArray("Distance")).astype(np.float64)
        if out0.GetNumberOfPoints() != ref.GetNumberOfPoints():
            log("WARNING: output 0 has %d points, reference %d"
                % (out0.GetNumberOfPoints(), ref.GetNumberOfPoints()))
    if out1 is not None and out1.GetPointData().GetArray("Distance") is not None:
        d1 = vtk_to_numpy(out1.GetPointData().GetArray("Distance")).astype(np.float64)
    return dt, d0, d1, f


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scan", default=DEFAULT_SCAN)
    ap.add_argument("--cache", default="/tmp/urbanmesh-bench")
    ap.add_argument("--min-faces", type=int, default=1000000)
    ap.add_argument("--repeats", type=int, default=3, help="vtkHausdorffCompare runs (best kept)")
    ap.add_argument("--threads", type=int, default=0, help="vtkHausdorffCompare threads (0: all)")
    ap.add_argument("--peer-subset", type=int, default=0,
                    help="time the VTK peer on this many random reference vertices and extrapolate")
    ap.add_argument("--seed", type=int, default=12345)
    ap.add_argument("--prepare-only", action="store_true")
    args = ap.parse_args()

    log("machine: %d cores, VTK_SMP_BACKEND_IN_USE=%s"
        % (os.cpu_count(), os.environ.get("VTK_SMP_BACKEND_IN_USE", "(unset)")))
    ref_path, cmp_path = prepare(args.scan, args.cache, args.min_faces)
    if args.prepare_only:
        return 0
    ref = read_ply(ref_path)
    cmp_ = read_ply(cmp_path)
    D = diag(ref)
    nref = ref.GetNumberOfPoints()
    log("reference: %d points, %d faces; compared: %d points, %d faces; bbox diagonal %.6g"
        % (nref, ref.GetNumberOfPolys(), cmp_.GetNumberOfPoints(), cmp_.GetNumberOfPolys(), D))

    t_rc, d_rc, _, f_rc = run_um(ref, cmp_, 0, args.repeats, args.threads)
    log("vtkHausdorffCompare ReferenceToCompared: %.3f s (best of %d), max %.6g, mean %.6g"
        % (t_rc, args.repeats, f_rc.GetReferenceToComparedMax(), f_rc.GetReferenceToComparedMean()))
    t_sym, d_sa, d_sb, f_sym = run_um(ref, cmp_, 2, args.repeats, args.threads)
    log("vtkHausdorffCompare Symmetric:           %.3f s (best of %d), Hausdorff %.6g"
        % (t_sym, args.repeats, f_sym.GetHausdorff()))

    rows = []
    if args.peer_subset <= 0:
        t_peer, pa, pb = run_peer(ref, cmp_)
        peer_note = "full run, both directions (serial)"
        idx = np.arange(nref)
        log("vtkHausdorffDistancePointSetFilter POINT_TO_CELL: %.3f s" % t_peer)
    else:
        rng = np.random.default_rng(args.seed)
        n2 = min(args.peer_subset, nref)
        n1 = max(1, n2 // 2)
        idx = np.sort(rng.choice(nref, size=n2, replace=False))
        t1, _, _ = run_peer(subset_cloud(ref, idx[:n1]), cmp_)
        t2, pa, pb = run_peer(subset_cloud(ref, idx), cmp_)
        slope = (t2 - t1) / (n2 - n1)
        fixed = max(0.0, t2 - slope * n2)
        # Estimate of the A->B direction only (locator builds + N reference-vertex queries); the
        # peer's B->A loop (compared vertices against the reference cells) is NOT included, so
        # the estimate is a lower bound of the peer's time and the ratio is conservative.
        t_peer = fixed + slope * nref
        peer_note = ("EXTRAPOLATED lower bound: A->B timed on %d and %d random reference vertices "
                     "(seed %d, vertex-cell clouds), %.3g us/query, fixed part %.2f s, scaled to %d "
                     "vertices; the peer's B->A direction is not included"
                     % (n1, n2, args.seed, slope * 1e6, fixed, nref))
        log("vtkHausdorffDistancePointSetFilter POINT_TO_CELL: ~%.3f s (%s)" % (t_peer, peer_note))
        pb = None

    diff_a = np.abs(d_rc[idx] - pa)
    diff_sym_a = np.abs(d_sa[idx] - pa)
    log("")
    log("| measure | vtkHausdorffCompare R->C | vtkHausdorffCompare Symmetric | VTK peer (POINT_TO_CELL) |")
    log("|---|---|---|---|")
    log("| wall time (s) | %.3f | %.3f | %.3f%s |" % (t_rc, t_sym, t_peer, " (extrapolated)" if args.peer_subset > 0 else ""))
    log("| speed-up vs peer | %.1fx | %.1fx | 1x |" % (t_peer / t_rc, t_peer / t_sym))
    log("| max abs diff of reference-vertex distances vs peer | %.3g | %.3g | - |" % (diff_a.max(), diff_sym_a.max()))
    log("| same, / bbox diagonal | %.3g | %.3g | - |" % (diff_a.max() / D, diff_sym_a.max() / D))
    if pb is not None and d_sb is not None:
        diff_b = np.abs(d_sb - pb)
        log("| max abs diff of compared-vertex distances vs peer | - | %.3g (%.3g of diag) | - |" % (diff_b.max(), diff_b.max() / D))
    log("| max distance ref->compared | %.6g | %.6g | %.6g |" % (d_rc.max(), d_sa.max(), pa.max() if args.peer_subset <= 0 else float('nan')))
    log("")
    log("peer: %s" % peer_note)
    log("reference vertices compared: %d; vertices with |diff| > 1e-6 diag: %d"
        % (len(idx), int((diff_a > 1e-6 * D).sum())))
    ok_same = diff_a.max() <= 1e-6 * D
    ok_fast = t_peer / t_rc >= 20
    log("goal identical (<= 1e-6 diag): %s; goal >= 20x (R->C vs peer): %s (%.1fx)"
        % ("MET" if ok_same else "NOT MET", "MET" if ok_fast else "NOT MET", t_peer / t_rc))
    return 0


if __name__ == "__main__":
    sys.exit(main())
