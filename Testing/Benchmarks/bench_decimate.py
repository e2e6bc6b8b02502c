#!/usr/bin/env pvpython
"""Benchmark (not a test): vtkFeaturePreservingDecimate against VTK and CGAL decimations.

Inputs (seed-scale Poisson meshes of the real scan ahn3_02533, see ../shared/data/README.md):
  meshes/ahn3_02533_poisson_d11.ply (1.485M faces) and meshes/ahn3_02533_poisson_d10.ply (412k),
each decimated to 10% and 3% of its faces (--quick: the d10 mesh only) by:
  um        vtkFeaturePreservingDecimate, Garland-Heckbert, FeaturePenalty NONE (plain QEM),
            TargetNumberOfFaces
  um+feat   vtkStructureTensorFeatures on the input mesh, then vtkFeaturePreservingDecimate with
            Garland-Heckbert + ADDITIVE, the thesis' mode (time = features + decimation)
  vtkQD     vtkQuadricDecimation, TargetReduction = 1 - budget / input faces
  vtkPro    vtkDecimatePro, same TargetReduction, PreserveTopology OFF (so it can reach the
            target; with it on it stops far above the budget), splitting on (default)
  cgalLT    CGAL 5.5 edge_collapse, LindstromTurk_cost/placement       (cgal_decimate lt)
  cgalGH    CGAL 5.5 edge_collapse, GarlandHeckbert_plane_policies      (cgal_decimate gh)
            both stopped by Count_stop_predicate (an edge count) set from the face budget:
            E0 - 1.5 (F0 - budget) edges, i.e. the budget for a closed mesh.
Each method runs in its own subprocess (pvpython for VTK/UrbanMesh, the cgal_decimate binary),
reads the input, and is timed around the decimation only (input already in memory; CGAL's soup
repair/orientation and Surface_mesh build excluded). Peak memory is the child's VmHWM (also
not os.wait4's ru_maxrss: Linux carries the forked parent's RSS over exec into it, so it
reads high by this process' size); "B/face peak" = VmHWM / input faces, "B/face work" =
(VmHWM - VmRSS just before decimating) / input faces (the decimation's own memory).

Quality, in this process, of each output against the ORIGINAL mesh:
  mean/RMS/max: vtkHausdorffCompare ReferenceToCompared, vertices only (original vertices to the
                output's triangles, exact), as % of the original's bbox diagonal;
  Hausdorff:    vtkHausdorffCompare Symmetric, vertices only, % of the diagonal;
  nm edges:     vtkFeatureEdges with only NonManifoldEdges on (edges used by > 2 faces);
  facing:       output faces whose unit normal n has dot(n, m) < 0, where m is the unit normal
                of the original face nearest to the output face's centroid (vtkStaticCellLocator).
                Lenient to a fault: on thin two-sided parts of the Poisson surface the nearest
                original face may lie on the other sheet, and slivers at creases face away from
                the nearer side, so correct outputs score tens to hundreds here.
  flipped:      the facing faces for which NO original face with dot(n, m) > 0 lies within
                d + R of the centroid (d: distance to the nearest original face, R: the face's
                circumradius, capped at its longest edge): the face is oriented against all of
                the original surface around it. Checked by injecting 20 reversed faces into a
                clean output: 16 of them flagged, nothing else.
  degen:        zero-area output faces (counted apart, neither facing nor flipped).
Ratios: speed = vtkQD time / method time; max/GH, max/LT = method's max / CGAL's max.
With --repeat N the methods of --repeat-methods (default um and vtkQD, the speed goal's pair)
are timed N times each, alternating, and the table shows the median (all runs in the notes):
single runs on this shared 2-core VM vary by +-30%.

  VTK_SMP_BACKEND_IN_USE=STDThread PYTHONPATH=/tmp/b-bench/lib/python3/dist-packages \
    LD_LIBRARY_PATH=/tmp/b-bench/lib pvpython Testing/Benchmarks/bench_decimate.py \
    --cgal /tmp/b-bench/bin/cgal_decimate [--quick] [--repeat 3] --out /tmp/bench_decimate.md
"""
import argparse
import json
import math
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import um_process_stats
from um_vtk_io import read_ply

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "meshes"))
METHODS = ["um", "um+feat", "vtkQD", "vtkPro", "cgalLT", "cgalGH"]


def log(*a):
    print(*a, flush=True)


def write_ply(pd, path):
    from vtkmodules.vtkIOPLY import vtkPLYWriter
    w = vtkPLYWriter()
    w.SetFileName(path)
    w.SetFileTypeToBinary()
    w.SetInputData(pd)
    if not w.Write():
        raise RuntimeError("cannot write " + path)


# ----------------------------------------------------------------------------- worker (child)
def worker(method, inp, budget, out):
    mesh = read_ply(inp)
    f0 = mesh.GetNumberOfPolys()
    reduction = 1.0 - budget / float(f0)
    extra = {}
    rss_before = um_process_stats.rss_kb()
    if method in ("um", "um+feat"):
        import urbanmesh
        src = mesh
        t0 = time.perf_counter()
        if method == "um+feat":
            feat = urbanmesh.vtkStructureTensorFeatures()
            feat.SetInputData(mesh)
            feat.Update()
            src = feat.GetOutput()
            arr = src.GetPointData().GetArray("IsFeature")
            nfeat = 0
            if arr is not None:
                from vtkmodules.util.numpy_support import vtk_to_numpy
                nfeat = int((vtk_to_numpy(arr) != 0).sum())
            extra["features_s"] = time.perf_counter() - t0
            extra["feature_points"] = nfeat
        t1 = time.perf_counter()
        dec = urbanmesh.vtkFeaturePreservingDecimate()
        dec.SetInputData(src)
        dec.SetTargetNumberOfFaces(budget)
        # Garland-Heckbert (the default until 20 December 2026): "um" is plain QEM, "um+feat"
        # the thesis' Additive penalty; the figures in results/ compare with those.
        dec.SetCostFunctionToGarlandHeckbert()
        if method == "um":
            dec.SetFeaturePenaltyToNone()
        else:
            dec.SetFeaturePenaltyToAdditive()
        dec.Update()
        t2 = time.perf_counter()
        res = dec.GetOutput()
        extra["decimate_s"] = t2 - t1
        secs = t2 - t0
    elif method == "vtkQD":
        from vtkmodules.vtkFiltersCore import vtkQuadricDecimation
        dec = vtkQuadricDecimation()
        dec.SetInputData(mesh)
        dec.SetTargetReduction(reduction)
        t0 = time.perf_counter()
        dec.Update()
        secs = time.perf_counter() - t0
        res = dec.GetOutput()
    elif method == "vtkPro":
        from vtkmodules.vtkFiltersCore import vtkDecimatePro
        dec = vtkDecimatePro()
        dec.SetInputData(mesh)
        dec.SetTargetReduction(reduction)
        dec.PreserveTopologyOff()
        t0 = time.perf_counter()
        dec.Update()
        secs = time.perf_counter() - t0
        res = dec.GetOutput()
    else:
        raise SystemExit("unknown method " + method)
    peak = um_process_stats.peak_rss_kb()
    write_ply(res, out)
    rec = dict(method=method, in_faces=f0, out_faces=res.GetNumberOfPolys(), secs=secs,
               peak_kb=peak, rss_before_kb=rss_before)
    rec.update(extra)
    print("RESULT " + json.dumps(rec), flush=True)


# ----------------------------------------------------------------------------- parent
def child_python():
    """The interpreter for the workers: this one, unless it is pvpython (whose sys.executable
    names a vtkpython that does not exist): then pvpython from PATH."""
    exe = sys.executable
    if exe and os.path.exists(exe) and os.path.basename(exe).startswith(("python", "pvpython")):
        return exe
    return shutil.which("pvpython") or shutil.which("pvbatch") or exe


def run_method(method, inp, budget, out, cgal, env):
    if method.startswith("cgal"):
        if not cgal or not os.path.exists(cgal):
            return None, "cgal_decimate not found (--cgal)"
        cmd = [cgal, "lt" if method == "cgalLT" else "gh", inp, out, str(budget)]
    else:
        cmd = [child_python(), os.path.abspath(__file__), "--worker", method, "--input", inp,
               "--budget", str(budget), "--output", out]
    # wait4 gives this child's own ru_maxrss (RUSAGE_CHILDREN would be the max over all children)
    t = time.perf_counter()
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        p = subprocess.Popen(cmd, stdout=fo, stderr=fe, env=env)
        _, status, ru = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        wall = time.perf_counter() - t
        fo.seek(0)
        fe.seek(0)
        so = fo.read().decode(errors="replace")
        se = fe.read().decode(errors="replace")
    if p.returncode != 0:
        return None, "exit %d: %s" % (p.returncode, (se or so).strip()[-400:])
    rec = None
    if method.startswith("cgal"):
        for line in so.splitlines():
            if line.startswith("method="):
                kv = dict(x.split("=", 1) for x in line.split())
                rec = dict(method=method, in_faces=int(kv["in_faces"]),
                           out_faces=int(kv["out_faces"]), secs=float(kv["simplify_s"]),
                           peak_kb=int(kv["peak_rss_kb"]), rss_before_kb=int(kv["rss_before_kb"]),
                           prep_s=float(kv["read_s"]) + float(kv["prep_s"]),
                           soup_was_mesh=int(kv["was_mesh"]))
    else:
        for line in so.splitlines():
            if line.startswith("RESULT "):
                rec = json.loads(line[7:])
    if rec is None:
        return None, "no result line: " + (so + se).strip()[-400:]
    rec["child_wall_s"] = wall
    rec["ru_maxrss_kb"] = ru.ru_maxrss
    return rec, None


def point_triangle_distance(np, p, A, B, C):
    """Exact distances from point p to the triangles (A[i], B[i], C[i]) (Voronoi regions of the
    closest point: vertex, edge or interior), vectorised over the triangles."""
    ab, ac, ap = B - A, C - A, p - A
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp, cp = p - B, p - C
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va, vb, vc = d3 * d6 - d5 * d4, d5 * d2 - d1 * d6, d1 * d4 - d3 * d2
    safe = lambda x: np.where(x != 0, x, 1e-300)
    den = safe(va + vb + vc)
    q = A + ab * (vb / den)[:, None] + ac * (vc / den)[:, None]
    m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
    q[m] = (A + ab * (d1 / safe(d1 - d3))[:, None])[m]
    m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
    q[m] = (A + ac * (d2 / safe(d2 - d6))[:, None])[m]
    m = (va <= 0) & (d4 >= d3) & (d5 >= d6)
    q[m] = (B + (C - B) * ((d4 - d3) / safe((d4 - d3) + (d5 - d6)))[:, None])[m]
    m = (d1 <= 0) & (d2 <= 0)
    q[m] = A[m]
    m = (d3 >= 0) & (d4 <= d3)
    q[m] = B[m]
    m = (d6 >= 0) & (d5 <= d6)
    q[m] = C[m]
    return np.linalg.norm(p - q, axis=1)


class Quality:
    """Distances, non-manifold edges and flips of outputs against one original mesh."""

    def __init__(self, orig_path):
        import numpy as np
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkCommonDataModel import vtkStaticCellLocator
        self.np = np
        self.orig = read_ply(orig_path)
        b = self.orig.GetBounds()
        self.diag = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
        self.orig_normals, ln, _ = self.face_normals(self.orig)
        self.orig_pts = vtk_to_numpy(self.orig.GetPoints().GetData()).astype(np.float64)
        self.orig_tri = vtk_to_numpy(self.orig.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        self.orig_degen = int((ln <= 1e-12 * self.diag * self.diag).sum())
        self.loc = vtkStaticCellLocator()
        self.loc.SetDataSet(self.orig)
        self.loc.BuildLocator()

    def face_normals(self, pd):
        np = self.np
        from vtkmodules.util.numpy_support import vtk_to_numpy
        pts = vtk_to_numpy(pd.GetPoints().GetData()).astype(np.float64)
        polys = pd.GetPolys()
        offs = vtk_to_numpy(polys.GetOffsetsArray())
        conn = vtk_to_numpy(polys.GetConnectivityArray())
        if not np.all(np.diff(offs) == 3):
            raise RuntimeError("non-triangle faces")
        tri = conn.reshape(-1, 3)
        a, b, c = pts[tri[:, 0]], pts[tri[:, 1]], pts[tri[:, 2]]
        n = np.cross(b - a, c - a)
        ln = np.linalg.norm(n, axis=1)
        unit = n / np.where(ln > 0, ln, 1.0)[:, None]
        return unit, ln, (a + b + c) / 3.0

    def evaluate(self, out_path):
        import urbanmesh
        from vtkmodules.vtkFiltersCore import vtkFeatureEdges
        np = self.np
        out = read_ply(out_path)
        res = {}
        # One Symmetric run gives both: ReferenceToCompared statistics (original vertices to the
        # output) and the symmetric Hausdorff distance (vertices only, no face samples).
        h = urbanmesh.vtkHausdorffCompare()
        h.SetReferenceData(self.orig)
        h.SetComparedData(out)
        h.SetDirectionToSymmetric()
        h.Update()
        res["mean"] = 100.0 * h.GetReferenceToComparedMean() / self.diag
        res["rms"] = 100.0 * h.GetReferenceToComparedRMS() / self.diag
        res["max"] = 100.0 * h.GetReferenceToComparedMax() / self.diag
        res["hausdorff"] = 100.0 * h.GetHausdorff() / self.diag
        fe = vtkFeatureEdges()
        fe.SetInputData(out)
        fe.BoundaryEdgesOff()
        fe.FeatureEdgesOff()
        fe.ManifoldEdgesOff()
        fe.NonManifoldEdgesOn()
        fe.Update()
        res["nm_edges"] = fe.GetOutput().GetNumberOfLines()
        unit, ln, cen = self.face_normals(out)
        closest = [0.0, 0.0, 0.0]
        from vtkmodules.vtkCommonCore import reference
        cid, sid, d2 = reference(0), reference(0), reference(0.0)
        nearest = np.empty(len(cen), dtype=np.int64)
        for i in range(len(cen)):
            self.loc.FindClosestPoint(cen[i], closest, cid, sid, d2)
            nearest[i] = cid.get()
        dots = np.einsum("ij,ij->i", unit, self.orig_normals[nearest])
        degen = ln <= 1e-12 * self.diag * self.diag
        facing = np.where((dots < 0) & ~degen)[0]
        res["facing"] = int(len(facing))
        res["flipped"] = self.confirmed_flips(out, unit, ln, cen, facing)
        res["degen"] = int(degen.sum())
        return res

    def confirmed_flips(self, out, unit, ln, cen, candidates):
        """Candidates with no same-oriented original face within d + R (see the docstring)."""
        np = self.np
        from vtkmodules.util.numpy_support import vtk_to_numpy
        from vtkmodules.vtkCommonCore import reference, vtkIdList
        pts = vtk_to_numpy(out.GetPoints().GetData()).astype(np.float64)
        tri = vtk_to_numpy(out.GetPolys().GetConnectivityArray()).reshape(-1, 3)
        op, ot = self.orig_pts, self.orig_tri
        closest = [0.0, 0.0, 0.0]
        cid, sid, d2 = reference(0), reference(0), reference(0.0)
        ids = vtkIdList()
        flips = 0
        for i in candidates:
            a, b, c = pts[tri[i, 0]], pts[tri[i, 1]], pts[tri[i, 2]]
            la, lb, lc = np.linalg.norm(b - c), np.linalg.norm(c - a), np.linalg.norm(a - b)
            area = 0.5 * ln[i]
            R = min(la * lb * lc / (4 * area), max(la, lb, lc))
            self.loc.FindClosestPoint(cen[i], closest, cid, sid, d2)
            r = math.sqrt(d2.get()) + R
            x, y, z = cen[i]
            self.loc.FindCellsWithinBounds([x - r, x + r, y - r, y + r, z - r, z + r], ids)
            cells = np.array([ids.GetId(k) for k in range(ids.GetNumberOfIds())], dtype=np.int64)
            same = cells[self.orig_normals[cells] @ unit[i] > 0] if len(cells) else cells
            if len(same) == 0 or not (point_triangle_distance(
                    np, cen[i], op[ot[same, 0]], op[ot[same, 1]], op[ot[same, 2]]) <= r).any():
                flips += 1
        return flips


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    ap.add_argument("--input", help=argparse.SUPPRESS)
    ap.add_argument("--budget", type=int, help=argparse.SUPPRESS)
    ap.add_argument("--output", help=argparse.SUPPRESS)
    ap.add_argument("--data", default=DATA, help="folder with the ahn3_02533_poisson_d1x.ply meshes")
    ap.add_argument("--cgal", default="/tmp/b-bench/bin/cgal_decimate", help="cgal_decimate binary")
    ap.add_argument("--quick", action="store_true", help="the d10 mesh only")
    ap.add_argument("--methods", default=",".join(METHODS))
    ap.add_argument("--fractions", default="0.10,0.03")
    ap.add_argument("--work", default="/tmp/urbanmesh-bench/decimate", help="output meshes")
    ap.add_argument("--out", default="bench_decimate.md", help="Markdown table written here")
    ap.add_argument("--repeat", type=int, default=1,
                    help="timed runs of each --repeat-methods method per mesh and target, "
                         "alternating between the methods; the table shows the median")
    ap.add_argument("--repeat-methods", default="um,vtkQD",
                    help="methods timed --repeat times (default: the pair of the speed goal)")
    args = ap.parse_args()
    if args.worker:
        worker(args.worker, args.input, args.budget, args.output)
        return 0

    env = dict(os.environ)
    env.setdefault("VTK_SMP_BACKEND_IN_USE", "STDThread")
    os.makedirs(args.work, exist_ok=True)
    meshes = ["ahn3_02533_poisson_d10.ply"] if args.quick else \
        ["ahn3_02533_poisson_d11.ply", "ahn3_02533_poisson_d10.ply"]
    fractions = [float(x) for x in args.fractions.split(",")]
    methods = args.methods.split(",")
    log("machine: %d cores (shared: timings are noisy), VTK_SMP_BACKEND_IN_USE=%s, started %s"
        % (os.cpu_count(), env["VTK_SMP_BACKEND_IN_USE"], time.strftime("%Y-%m-%d %H:%M:%S")))
    t_start = time.perf_counter()
    rows = []
    failures = []
    inputs_info = []
    for mname in meshes:
        inp = os.path.join(args.data, mname)
        q = Quality(inp)
        f0 = q.orig.GetNumberOfPolys()
        log("== %s: %d vertices, %d faces (%d of zero area), bbox diagonal %.4g"
            % (mname, q.orig.GetNumberOfPoints(), f0, q.orig_degen, q.diag))
        inputs_info.append("%s: %d faces, %d of zero area in the input" % (mname, f0, q.orig_degen))
        for frac in fractions:
            budget = int(round(frac * f0))
            for m in methods:
                out = os.path.join(args.work, "%s_%02d_%s.ply" % (mname[:-4], int(round(frac * 100)), m.replace("+", "_")))
                rec, err = run_method(m, inp, budget, out, args.cgal, env)
                if err:
                    log("  %s %d%% %s FAILED: %s" % (mname, frac * 100, m, err))
                    failures.append((mname, frac, m, err))
                    continue
                rec.update(mesh=mname, frac=frac, budget=budget)
                rec.update(q.evaluate(out))
                log("  %-8s %4.0f%% -> %7d faces  %7.2f s  peak %6.0f MB  mean %.6f%%  max %.4f%%  nm %d  facing %d  flipped %d  degen %d%s"
                    % (m, frac * 100, rec["out_faces"], rec["secs"], rec["peak_kb"] / 1024.0, rec["mean"],
                       rec["max"], rec["nm_edges"], rec["facing"], rec["flipped"], rec["degen"],
                       ("  (features %.2f s + decimate %.2f s, %d feature points)"
                        % (rec["features_s"], rec["decimate_s"], rec["feature_points"])) if "features_s" in rec else ""))
                rec["secs_runs"] = [rec["secs"]]
                rows.append(rec)
            # Further timed runs of the repeated methods (no quality: the output is the same),
            # alternating the order so that drifts of the shared machine hit both alike.
            rep = [m for m in methods if m in args.repeat_methods.split(",")]
            for i in range(1, max(1, args.repeat)):
                for m in (rep[::-1] if i % 2 else rep):
                    r0 = next((r for r in rows if r["mesh"] == mname and r["frac"] == frac
                               and r["method"] == m), None)
                    if r0 is None:
                        continue
                    out = os.path.join(args.work, "repeat_%s.ply" % m.replace("+", "_"))
                    rec, err = run_method(m, inp, budget, out, args.cgal, env)
                    if err:
                        log("  %s %d%% %s repeat FAILED: %s" % (mname, frac * 100, m, err))
                        continue
                    r0["secs_runs"].append(rec["secs"])
                    if "decimate_s" in rec:
                        r0.setdefault("decimate_runs", [r0["decimate_s"]]).append(rec["decimate_s"])
                    log("  %-8s %4.0f%% repeat %d: %7.2f s" % (m, frac * 100, i + 1, rec["secs"]))
            for r in rows:
                if r["mesh"] == mname and r["frac"] == frac and len(r["secs_runs"]) > 1:
                    r["secs"] = statistics.median(r["secs_runs"])
                    if "decimate_runs" in r:
                        r["decimate_s"] = statistics.median(r["decimate_runs"])
        del q

    # ratios
    def find(mesh, frac, method):
        for r in rows:
            if r["mesh"] == mesh and r["frac"] == frac and r["method"] == method:
                return r
        return None

    header = ("| mesh | target | method | out faces | time (s) | speed vs vtkQD | peak RSS (MB) | B/face peak "
              "| B/face work | mean % | RMS % | max % | max/GH | max/LT | Hausdorff % | nm edges | facing | flipped | degen |")
    lines = [header, "|" + "|".join(["---"] * (header.count("|") - 1)) + "|"]
    for r in rows:
        qd = find(r["mesh"], r["frac"], "vtkQD")
        gh = find(r["mesh"], r["frac"], "cgalGH")
        lt = find(r["mesh"], r["frac"], "cgalLT")
        speed = qd["secs"] / r["secs"] if qd and r["secs"] > 0 else None
        lines.append("| %s | %d%% (%d) | %s | %d | %.2f | %s | %.0f | %.0f | %.0f | %.5f | %.5f | %.4f | %s | %s | %.4f | %d | %d | %d | %d |" % (
            r["mesh"].replace("ahn3_02533_poisson_", "").replace(".ply", ""), round(r["frac"] * 100), r["budget"],
            r["method"], r["out_faces"], r["secs"], fmt(speed, ".2f") + ("x" if speed else ""),
            r["peak_kb"] / 1024.0, r["peak_kb"] * 1024.0 / r["in_faces"],
            (r["peak_kb"] - r["rss_before_kb"]) * 1024.0 / r["in_faces"],
            r["mean"], r["rms"], r["max"],
            fmt(r["max"] / gh["max"] if gh and gh["max"] > 0 else None, ".2f"),
            fmt(r["max"] / lt["max"] if lt and lt["max"] > 0 else None, ".2f"),
            r["hausdorff"], r["nm_edges"], r["facing"], r["flipped"], r["degen"]))
    notes = [
        "",
        "time: the decimation only, input in memory (um+feat: features + decimation; CGAL: edge_collapse only, "
        "soup repair/orientation/Surface_mesh build excluded). peak RSS: the child's VmHWM. "
        "B/face peak = VmHWM / input faces; B/face work = (VmHWM - VmRSS before decimating) / input faces.",
        "mean/RMS/max: original vertices to the output (vtkHausdorffCompare ReferenceToCompared), % of bbox "
        "diagonal; Hausdorff: symmetric, vertices only. nm edges: vtkFeatureEdges NonManifoldEdges. "
        "facing: output faces with dot(normal, normal of the original face nearest its centroid) < 0 (lenient: "
        "thin two-sided sheets and crease slivers count too); flipped: facing faces with no same-oriented "
        "original face within d + R of the centroid (d: distance to the nearest original face, R: the face's "
        "circumradius capped at its longest edge), i.e. oriented against all the surface around them; "
        "degen: zero-area output faces (neither).",
        "vtkPro: vtkDecimatePro with PreserveTopology OFF (splitting on) so it reaches the target. "
        "CGAL: Count_stop_predicate (edges) at E0 - 1.5 (F0 - budget).",
        "2 cores, machine shared with other engineers: timings are noisy; compare ratios within a run.",
    ]
    extra = []
    for r in rows:
        if len(r["secs_runs"]) > 1:
            extra.append("%s %s %d%%: time = median of %d runs (%s s)" % (
                r["method"], r["mesh"], round(r["frac"] * 100), len(r["secs_runs"]),
                ", ".join("%.2f" % x for x in r["secs_runs"])))
    for r in rows:
        if "features_s" in r:
            runs = r.get("decimate_runs", [])
            extra.append("um+feat %s %d%%: features %.2f s (first run) + decimation %.2f s%s, %d feature points" % (
                r["mesh"], round(r["frac"] * 100), r["features_s"], r["decimate_s"],
                " (median of %s)" % ", ".join("%.2f" % x for x in runs) if len(runs) > 1 else "",
                r["feature_points"]))
        if "soup_was_mesh" in r and not r["soup_was_mesh"]:
            extra.append("%s %s %d%%: input soup was not a valid polygon mesh after repair: orient_polygon_soup "
                         "used (CGAL input %d faces; prep %.2f s)" % (r["method"], r["mesh"], round(r["frac"] * 100),
                                                                      r["in_faces"], r["prep_s"]))
    goals = []
    for mname in meshes:
        for frac in fractions:
            um = find(mname, frac, "um")
            qd = find(mname, frac, "vtkQD")
            gh = find(mname, frac, "cgalGH")
            for key in ("um", "um+feat"):
                u = find(mname, frac, key)
                if not u or not qd:
                    continue
                g = ["%s %s %d%%:" % (key, mname, round(frac * 100))]
                bpw = (u["peak_kb"] - u["rss_before_kb"]) * 1024.0 / u["in_faces"]
                if key == "um+feat":
                    # The speed, memory and distance goals are set for plain QEM (no feature
                    # mask), the comparison vtkQD and CGAL can be held to; the penalty trades
                    # distance for features by design. Only the validity goal holds for every
                    # output. The rest is shown for reference, the decimation apart from the
                    # features filter.
                    g.append("(reference, the goals are for no feature mask) decimation alone %.1fx vtkQD, "
                             "with the features filter %.1fx; %.0f B/face above the loaded input, features "
                             "filter included; mean %.6f vs vtkQD %.6f;"
                             % (qd["secs"] / u["decimate_s"], qd["secs"] / u["secs"], bpw,
                                u["mean"], qd["mean"]))
                else:
                    sp = qd["secs"] / u["secs"]
                    g.append("speed %.1fx vtkQD (goal >= 10x: %s);" % (sp, "met" if sp >= 10 else "NOT met"))
                    bpf = u["peak_kb"] * 1024.0 / u["in_faces"]
                    g.append("%.0f B/face above the loaded input (goal <= 150: %s; whole process %.0f);"
                             % (bpw, "met" if bpw <= 150 else "NOT met", bpf))
                    g.append("mean %.6f vs vtkQD %.6f (%s);" % (u["mean"], qd["mean"], "met" if u["mean"] <= qd["mean"] else "NOT met"))
                    if gh:
                        g.append("max %.4f vs CGAL GH %.4f (%s);" % (u["max"], gh["max"], "met" if u["max"] <= gh["max"] else "NOT met"))
                g.append("nm %d, flipped %d (%s)" % (u["nm_edges"], u["flipped"],
                                                     "met" if u["nm_edges"] == 0 and u["flipped"] == 0 else "NOT met"))
                goals.append(" ".join(g))
    text = "\n".join(lines + notes + inputs_info + [""] + extra + [""] + ["Goals (UrbanMesh):"] + goals)
    if failures:
        text += "\n\nFailed runs:\n" + "\n".join("%s %d%% %s: %s" % (a, b * 100, c, d) for a, b, c, d in failures)
    log("")
    log(text)
    log("")
    log("total benchmark time %.1f s" % (time.perf_counter() - t_start))
    with open(args.out, "w") as f:
        f.write("# bench_decimate.py, %s\n\n" % time.strftime("%Y-%m-%d %H:%M"))
        f.write(text + "\n")
    log("Markdown written to " + args.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
