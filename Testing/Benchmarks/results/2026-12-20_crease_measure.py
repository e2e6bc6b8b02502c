"""Steering figures for issue 16's crease goal (20 December 2026): where LT + LINES loses crease
recall, and the variants tried. Not the official measures (Examples/Evaluation has those).
Grown from 2026-12-19_decimate_measure.py (same reconstruction, mean, feat-mean and crease
recall); used for 2026-12-20_crease.md.

Methods: ltl (CostFunction LINDSTROM_TURK_LAZY, NONE), ltl-linesfree (LT lazy + LINES with
LockLineEnds off, feature edges from IsFeature and FeatureAngle in the filter), ltl-stl (LT lazy
+ LINES, LockLineEnds off, the lines of vtkStructureTensorFeatures' port 1 on the decimator's
input 1), lt (CGAL LT; outputs already in --work are reused). --set NAME=VALUE calls
d.SetNAME(VALUE) on our decimator (for options added on this branch).

--classify: for each method, the input crease samples (input edges > 30 deg, one every half
spacing) by source (on a decimator line: both ends IsFeature, > FeatureAngle, piece of
>= MinimumLineEdges; nomask: an end not IsFeature; short: a piece below MinimumLineEdges; and
whether the structure-tensor lines pass within 0.5 spacing) against what became of them in the
output: hit (an output edge > 20 deg within 0.25 spacing: the recall), flat (an output edge
within 0.25 spacing, but < 20 deg), near (an output edge > 20 deg within 1 spacing), gone.

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
      python3 2026-12-20_crease_measure.py --cgal <build>/bin/cgal_decimate scan.ply ...
"""
import argparse
import os
import sys
import time
import types

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "..", "Examples", "Evaluation"))
import evaluate  # noqa: E402

from scipy.spatial import cKDTree  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkDataObject  # noqa: E402
from vtkmodules.vtkIOPLY import vtkPLYReader  # noqa: E402
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter  # noqa: E402


def arrays(poly):
    pts = vtk_to_numpy(poly.GetPoints().GetData()).astype(np.float64)
    conn = vtk_to_numpy(poly.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    return pts, conn


def edge_dihedrals(pts, tris):
    """(edges (a < b), angle in degrees between the normals of their two faces) for the edges
    with exactly two faces."""
    n = np.cross(pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    f = np.tile(np.arange(len(tris)), 3)
    e.sort(axis=1)
    key = e[:, 0].astype(np.int64) * (len(pts) + 1) + e[:, 1]
    order = np.argsort(key, kind="stable")
    key, e, f = key[order], e[order], f[order]
    uniq, start, count = np.unique(key, return_index=True, return_counts=True)
    two = start[count == 2]
    dots = np.clip(np.einsum("ij,ij->i", n[f[two]], n[f[two + 1]]), -1, 1)
    return e[two], np.degrees(np.arccos(dots))


def all_edges(tris):
    e = np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]], tris[:, [2, 0]]])
    e.sort(axis=1)
    return np.unique(e, axis=0)


def sharp_edges(pts, tris, deg):
    e, ang = edge_dihedrals(pts, tris)
    return e[ang > deg]


def sample_edges(pts, edges, step, with_index=False):
    out, idx = [], []
    for i, (a, b) in enumerate(edges):
        pa, pb = pts[a], pts[b]
        k = max(1, int(np.ceil(np.linalg.norm(pb - pa) / step)))
        t = (np.arange(k) + 0.5) / k
        out.append(pa + t[:, None] * (pb - pa))
        idx.append(np.full(k, i))
    s = np.concatenate(out) if out else np.zeros((0, 3))
    if with_index:
        return s, (np.concatenate(idx) if idx else np.zeros(0, int))
    return s


def crease_recall(in_pts, in_tris, out_poly, spacing):
    src = sample_edges(in_pts, sharp_edges(in_pts, in_tris, 30), 0.5 * spacing)
    op, ot = arrays(out_poly)
    dst = sample_edges(op, sharp_edges(op, ot, 20), 0.05 * spacing)
    if len(src) == 0:
        return float("nan"), 0
    if len(dst) == 0:
        return 0.0, len(src)
    d, _ = cKDTree(dst).query(src)
    return float(np.mean(d <= 0.25 * spacing)), len(src)


def pieces(nv, edges):
    """Per edge, the number of edges of its connected piece."""
    parent = np.arange(nv)

    def find(x):
        r = x
        while parent[r] != r:
            r = parent[r]
        while parent[x] != r:
            parent[x], x = r, parent[x]
        return r

    for a, b in edges:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    roots = np.array([find(a) for a, _ in edges], dtype=np.int64)
    if len(roots) == 0:
        return roots
    _, inv, cnt = np.unique(roots, return_inverse=True, return_counts=True)
    return cnt[inv]


class Classifier:
    """The input crease samples with their source class (see the module doc)."""

    def __init__(self, pts, tris, is_feature, spacing, stl_edges, feature_angle, min_edges):
        self.spacing = spacing
        e, ang = edge_dihedrals(pts, tris)
        e30 = e[ang > 30]
        self.src, idx = sample_edges(pts, e30, 0.5 * spacing, with_index=True)
        mask = is_feature[e30[:, 0]] & is_feature[e30[:, 1]]
        # the decimator's own lines (vtkFeaturePreservingDecimate FeatureEdgesFromMask)
        cand = e[(ang > feature_angle) & is_feature[e[:, 0]] & is_feature[e[:, 1]]]
        size = pieces(len(pts), cand)
        line_keys = set(map(tuple, cand[size >= min_edges]))
        on_line = np.array([tuple(x) in line_keys for x in e30])
        cls = np.where(on_line, 0, np.where(~mask, 1, 2))
        self.src_class = cls[idx]
        # all > 30 deg edges: long creases or specks (noise)
        psize = pieces(len(pts), e30)[idx]
        self.src_long = psize >= 20
        if stl_edges is not None and len(stl_edges):
            s = sample_edges(pts, stl_edges, 0.1 * spacing)
            d, _ = cKDTree(s).query(self.src)
            self.src_stl = d <= 0.5 * spacing
        else:
            self.src_stl = np.zeros(len(self.src), bool)

    def classify(self, out_poly):
        op, ot = arrays(out_poly)
        sp = self.spacing
        sharp = sample_edges(op, sharp_edges(op, ot, 20), 0.05 * sp)
        anye = sample_edges(op, all_edges(ot), 0.05 * sp)
        d_sharp, _ = cKDTree(sharp).query(self.src) if len(sharp) else (np.full(len(self.src), 1e30), 0)
        d_any, _ = cKDTree(anye).query(self.src)
        hit = d_sharp <= 0.25 * sp
        flat = ~hit & (d_any <= 0.25 * sp)
        near = ~hit & ~flat & (d_sharp <= 1.0 * sp)
        gone = ~hit & ~flat & ~near
        return np.stack([hit, flat, near, gone], axis=1)

    def table(self, out_poly, name):
        r = self.classify(out_poly)
        n = len(self.src)
        rows = [("all", np.ones(n, bool)), ("line", self.src_class == 0),
                ("nomask", self.src_class == 1), ("short", self.src_class == 2),
                ("long>=20", self.src_long), ("speck<20", ~self.src_long),
                ("stl", self.src_stl), ("line&stl", (self.src_class == 0) & self.src_stl),
                ("!line&stl", (self.src_class != 0) & self.src_stl)]
        lines = ["  classify %s: share of samples | hit flat near gone (within the row)" % name]
        for label, m in rows:
            k = max(1, int(m.sum()))
            c = r[m].sum(axis=0) / k
            lines.append("    %-10s %5.3f | %5.3f %5.3f %5.3f %5.3f" % (
                label, m.sum() / n, c[0], c[1], c[2], c[3]))
        return "\n".join(lines)


def load_input(scan, args):
    name = os.path.splitext(os.path.basename(scan))[0]
    cache = os.path.join(args.work, name + "_input.vtp")
    if os.path.exists(cache):
        r = vtkXMLPolyDataReader()
        r.SetFileName(cache)
        r.Update()
        mesh = r.GetOutput()
        spacing = float(open(cache + ".spacing").read())
    else:
        ns = types.SimpleNamespace(depth=0, trim_factor=2.5, threads=args.threads)
        mesh, info = evaluate.reconstruct(scan, ns)
        spacing = info["mesh_spacing"]
        w = vtkXMLPolyDataWriter()
        w.SetInputData(mesh)
        w.SetFileName(cache)
        w.Write()
        open(cache + ".spacing", "w").write(repr(spacing))
    in_ply = os.path.join(args.work, name + "_input.ply")
    if not os.path.exists(in_ply):
        evaluate.write_geometry_ply(mesh, in_ply)
    return name, mesh, spacing, in_ply


def add_common_args(ap, work, methods):
    """The options both steering scripts take (scans, budgets, the LINES settings, cache)."""
    ap.add_argument("scans", nargs="+")
    ap.add_argument("--cgal", default="")
    ap.add_argument("--budgets", type=float, nargs="+", default=[0.05, 0.03, 0.01])
    ap.add_argument("--feature-angle", type=float, default=30)
    ap.add_argument("--edge-weight", type=float, default=10)
    ap.add_argument("--min-edges", type=int, default=5)
    ap.add_argument("--work", default=work)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--methods", nargs="+", default=methods)


def scan_input(scan, args):
    """The cached reconstruction of a scan with what the rows measure against."""
    name, mesh, spacing, in_ply = load_input(scan, args)
    s = types.SimpleNamespace(name=name, mesh=mesh, spacing=spacing, in_ply=in_ply)
    s.faces0 = mesh.GetNumberOfPolys()
    s.is_feature = vtk_to_numpy(mesh.GetPointData().GetArray("IsFeature")) != 0
    s.in_pts, s.in_tris = arrays(mesh)
    return s


def print_scan_header(s):
    print("== %s: %d faces, %d feature vertices, spacing %.4f" % (
        s.name, s.faces0, int(s.is_feature.sum()), s.spacing), flush=True)


def cgal_lt(s, budget, target, args):
    """CGAL LT's output at this budget (reused from --work); None without --cgal."""
    if not args.cgal:
        return None
    out_ply = os.path.join(args.work, "%s_lt_%g.ply" % (s.name, budget))
    if not os.path.exists(out_ply):
        evaluate.run_cgal_budget(args.cgal, "lt", s.in_ply, out_ply, target)
    r = vtkPLYReader()
    r.SetFileName(out_ply)
    r.Update()
    return r.GetOutput()


def print_row(label, budget, s, out, extra, args, comparer=None):
    """One table row: faces, mean and feature-vertex mean distance (% of the diagonal), crease
    recall; with --official also the evaluation's feature measures. A comparer made once per scan
    (evaluate.Comparer) saves the analysis of the input's creases on every row."""
    if comparer is None:
        comparer = evaluate.Comparer(s.mesh, s.is_feature, 0.5 * s.spacing, args.threads)
    m = comparer.measure(out)
    dist = vtk_to_numpy(comparer.forward.GetOutput(0).GetPointData().GetArray("Distance"))
    diag = m["diag"]
    recall, nsamp = crease_recall(s.in_pts, s.in_tris, out, s.spacing)
    print("%-8s %4.1f%% faces %7d  mean %.5f%%  feat-mean %.5f%%  crease %.3f (%d "
          "samples)%s" % (label, 100 * budget, out.GetNumberOfPolys(),
                          100 * dist.mean() / diag,
                          100 * dist[s.is_feature].mean() / diag, recall, nsamp,
                          extra), flush=True)
    if getattr(args, "official", False):
        print("  official %-8s crest-recall %.3f (wide %.3f)  IsFeature-err %.4f s  "
              "crest-vertex-err %.4f s  normal-dev %.2f deg" % (
                  label, m["crease_recall"], m["crease_recall_wide"],
                  m["isfeature_err_mean"], m["crease_vertex_err_mean"],
                  m["normal_dev_mean"]), flush=True)


def stl_lines(name, mesh, args):
    """The structure-tensor feature lines (port 1) of the cached mesh, cached too."""
    import urbanmesh

    cache = os.path.join(args.work, name + "_stlines.vtp")
    r = vtkXMLPolyDataReader()
    if not os.path.exists(cache):
        f = urbanmesh.vtkStructureTensorFeatures()
        f.SetInputData(mesh)
        f.SetNumberOfThreads(args.threads)
        f.Update()
        w = vtkXMLPolyDataWriter()
        w.SetInputData(f.GetOutput(1))
        w.SetFileName(cache)
        w.Write()
    r.SetFileName(cache)
    r.Update()
    lines = r.GetOutput()
    edges = []
    cells = lines.GetLines()
    conn = vtk_to_numpy(cells.GetConnectivityArray())
    offs = vtk_to_numpy(cells.GetOffsetsArray())
    for i in range(len(offs) - 1):
        ids = conn[offs[i]:offs[i + 1]]
        for k in range(len(ids) - 1):
            edges.append(sorted((int(ids[k]), int(ids[k + 1]))))
    return lines, np.array(edges, dtype=np.int64).reshape(-1, 2)


def spacing_of(pts, tris):
    """Mean edge length (the measures' spacing)."""
    e = all_edges(tris)
    return float(np.linalg.norm(pts[e[:, 1]] - pts[e[:, 0]], axis=1).mean())


def edge_lines(method, pts, tris, is_feature, target=0):
    """ltl-edges:MASK:ANGLE:MIN[:chain][:budgetB]: the input edges above ANGLE deg whose ends are IsFeature
    (MASK both), one end (one) or any (none), in pieces of >= MIN edges, as 2-point lines for
    the decimator's FeatureLines input; planesA: only those whose side planes (1-2.5 spacings
    across) are > A deg apart, ranked by that angle; chain: cut at junctions first (no edge at a
    vertex of three or more of them); budgetB: only the sharpest of them, as many as keep at most
    B * (face target) edges in pieces of >= MIN."""
    from vtkmodules.util.numpy_support import numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    spec = method.split(":")
    _, mask, angle, mn = spec[:4]
    chain = "chain" in spec[4:]
    share = [float(x[6:]) for x in spec[4:] if x.startswith("budget")]
    e, ang = edge_dihedrals(pts, tris)
    keep = ang > float(angle)
    if mask == "both":
        keep &= is_feature[e[:, 0]] & is_feature[e[:, 1]]
    elif mask == "one":
        keep &= is_feature[e[:, 0]] | is_feature[e[:, 1]]
    e, ang = e[keep], ang[keep]
    planes = [float(x[6:]) for x in spec[4:] if x.startswith("planes")]
    if planes:
        # planesA: only the edges whose side planes at 1-2.5 spacings are > A deg apart, the
        # budget ranked by that angle instead of the edge's own dihedral
        pa = side_plane_angles(pts, tris, e, spacing_of(pts, tris))
        keep = pa > planes[0]
        e, ang = e[keep], pa[keep]
    if share and target and "bypiece" in spec[4:]:
        # the largest pieces first, whole, while they fit in share * target edges
        size = pieces(len(pts), e)
        parent = {}
        roots = np.zeros(len(e), np.int64)
        # piece id per edge: the smallest vertex reachable (recomputed with a small union-find)
        par = np.arange(len(pts))

        def find(x):
            while par[x] != x:
                par[x] = par[par[x]]
                x = par[x]
            return x

        for a, b in e:
            ra, rb = find(a), find(b)
            if ra != rb:
                par[max(ra, rb)] = min(ra, rb)
        roots = np.array([find(a) for a, _ in e])
        order = np.lexsort((roots, -size))
        cap = share[0] * target
        keep = np.zeros(len(e), bool)
        used = 0
        i = 0
        while i < len(order):
            j = i
            while j < len(order) and roots[order[j]] == roots[order[i]]:
                j += 1
            n = j - i
            if n < int(mn) or used + n > cap:
                break
            keep[order[i:j]] = True
            used += n
            i = j
        e = e[keep]
        share = []
    if share and target:
        # the sharpest edges first: the most k whose pieces >= MIN keep <= share * target edges
        order = np.argsort(-ang, kind="stable")
        cap = share[0] * target
        lo, hi = 0, len(order)
        while lo < hi:
            k = (lo + hi + 1) // 2
            sub = e[order[:k]]
            if np.sum(pieces(len(pts), sub) >= int(mn)) <= cap:
                lo = k
            else:
                hi = k - 1
        e = e[np.sort(order[:lo])]
    if chain:
        # cut at junctions: drop the edges at vertices of three or more, keep the chains
        deg = np.bincount(e.reshape(-1), minlength=len(pts))
        e = e[(deg[e[:, 0]] <= 2) & (deg[e[:, 1]] <= 2)]
    e = e[pieces(len(pts), e) >= int(mn)]
    cells = vtkCellArray()
    offs = np.arange(0, 2 * len(e) + 1, 2, dtype=np.int64)
    cells.SetData(numpy_to_vtkIdTypeArray(offs, deep=True),
                  numpy_to_vtkIdTypeArray(e.reshape(-1).astype(np.int64), deep=True))
    poly = vtkPolyData()
    poly.SetLines(cells)
    return poly


def side_plane_angles(pts, tris, edges, spacing, inner=1.0, outer=2.5):
    """Per edge, the angle (degrees) between the two side planes of its crease: area-weighted
    planes of the faces whose centroids lie inner..outer spacings from the edge's midpoint
    across the crease (the direction of the cross product of its two face normals), split by
    the side of its two faces' normals; 0 where a side has fewer than two faces."""
    fn = np.cross(pts[tris[:, 1]] - pts[tris[:, 0]], pts[tris[:, 2]] - pts[tris[:, 0]])
    area = np.linalg.norm(fn, axis=1)
    n = fn / np.maximum(area[:, None], 1e-300)
    cen = pts[tris].mean(axis=1)
    faces_of = {}
    wanted = set(map(tuple, edges))
    for f, t in enumerate(tris):
        for a, b in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
            k = (min(a, b), max(a, b))
            if k in wanted:
                faces_of.setdefault(k, []).append(f)
    tree = cKDTree(cen)
    out = np.zeros(len(edges))
    for i, (a, b) in enumerate(edges):
        fs = faces_of.get((a, b), [])
        if len(fs) != 2:
            continue
        n1, n2 = n[fs[0]], n[fs[1]]
        along = np.cross(n1, n2)
        if np.linalg.norm(along) == 0:
            continue
        along /= np.linalg.norm(along)
        m = 0.5 * (pts[a] + pts[b])
        ids = np.array(tree.query_ball_point(m, outer * spacing * 1.5))
        d = cen[ids] - m
        r = np.linalg.norm(d - np.outer(d @ along, along), axis=1)
        ids = ids[(r >= inner * spacing) & (r <= outer * spacing)]
        s = n[ids] @ (n1 - n2)
        g = [ids[s > 0], ids[s < 0]]
        if min(len(g[0]), len(g[1])) < 2:
            continue
        na, nb = [(n[x] * area[x, None]).sum(0) for x in g]
        na /= np.linalg.norm(na)
        nb /= np.linalg.norm(nb)
        out[i] = np.degrees(np.arccos(np.clip(na @ nb, -1, 1)))
    return out


def parse_value(v):
    for cast in (int, float):
        try:
            return cast(v)
        except ValueError:
            pass
    return v


def decimate(method, mesh, lines, target, args):
    import urbanmesh

    d = urbanmesh.vtkFeaturePreservingDecimate()
    d.SetInputData(mesh)
    d.SetTargetNumberOfFaces(target)
    d.SetNumberOfThreads(args.threads)
    d.SetInputArrayToProcess(0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "IsFeature")
    d.SetCostFunctionToLindstromTurkLazy()
    if method == "ltl":
        d.SetFeaturePenaltyToNone()
    else:
        d.SetFeaturePenaltyToLines()
        d.SetFeatureAngle(args.feature_angle)
        d.SetFeatureEdgeWeight(args.edge_weight)
        d.SetMinimumLineEdges(args.min_edges)
        d.SetLockLineEnds(False)
        if method == "ltl-stl":
            d.SetInputData(1, lines["stl"] if isinstance(lines, dict) else lines)
        elif method.startswith("ltl-edges"):
            d.SetInputData(1, lines[method] if "budget" not in method else
                           edge_lines(method, *lines["_mesh"], target))
    for kv in args.set:
        k, v = kv.split("=", 1)
        getattr(d, "Set" + k)(parse_value(v))
    t0 = time.perf_counter()
    d.Update()
    extra = " %.2f s" % (time.perf_counter() - t0)
    if method != "ltl":
        extra += " edges %d corners %d" % (d.GetNumberOfFeatureEdges(), d.GetNumberOfLineCorners())
        if d.GetLineApexRadius() > 0:
            extra += " moved %d" % d.GetNumberOfLineVerticesMoved()
    return d.GetOutput(), extra


def main():
    ap = argparse.ArgumentParser()
    add_common_args(ap, "/tmp/um_crease", ["ltl-linesfree", "lt"])
    ap.add_argument("--set", nargs="*", default=[], help="NAME=VALUE: d.SetNAME(VALUE)")
    ap.add_argument("--label", default="", help="suffix of our methods' names in the table")
    ap.add_argument("--classify", action="store_true")
    ap.add_argument("--official", action="store_true",
                    help="also print vtkHausdorffCompare's feature measures (Examples/Evaluation: "
                    "crest samples, creases at the scale of a spacing)")
    args = ap.parse_args()

    os.makedirs(args.work, exist_ok=True)
    for scan in args.scans:
        s = scan_input(scan, args)
        in_pts, in_tris, is_feature = s.in_pts, s.in_tris, s.is_feature
        lines, stl_edges = (stl_lines(s.name, s.mesh, args)
                            if args.classify or "ltl-stl" in args.methods else (None, None))
        print_scan_header(s)
        for method in args.methods:
            if method.startswith("ltl-edges"):
                if not isinstance(lines, dict):
                    lines = {"stl": lines}
                lines[method] = edge_lines(method, in_pts, in_tris, is_feature)
                lines["_mesh"] = (in_pts, in_tris, is_feature)
        cl = None
        if args.classify:
            cl = Classifier(in_pts, in_tris, is_feature, s.spacing, stl_edges,
                            args.feature_angle, args.min_edges)
            print("  %d structure-tensor line edges" % len(stl_edges))
        # one Comparer per scan: vtkHausdorffCompare keeps its analysis of the input's creases
        comparer = evaluate.Comparer(s.mesh, s.is_feature, 0.5 * s.spacing, args.threads)
        for budget in args.budgets:
            target = int(round(budget * s.faces0))
            for method in args.methods:
                if method == "lt":
                    out = cgal_lt(s, budget, target, args)
                    if out is None:
                        continue
                    extra, label = "", method
                else:
                    out, extra = decimate(method, s.mesh, lines, target, args)
                    label = method + args.label
                print_row(label, budget, s, out, extra, args, comparer)
                if cl is not None:
                    print(cl.table(out, label), flush=True)

if __name__ == "__main__":
    main()
