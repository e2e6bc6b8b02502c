"""UrbanMesh evaluation (issue 7): UrbanMesh's feature-preserving decimation against its peers.

For every scan (default: every *.ply in ../shared/data/city3d/) it
  1. reconstructs a trimmed mesh with urbanmesh.vtkPoissonSurface (depth and trim distance chosen
     from the scan's point spacing, printed),
  2. marks feature vertices with urbanmesh.vtkStructureTensorFeatures,
  3. decimates that SAME mesh to every face budget (fractions of the input faces) with
       UrbanMesh         vtkFeaturePreservingDecimate, ADDITIVE penalty (thesis eq. 4.5)
       UrbanMesh x10     the same with PenaltyScale 10
       UrbanMesh QEM     the same with FeaturePenalty NONE (plain quadric edge collapse)
       GH (VTK)          vtkQuadricDecimation
       LT (CGAL), GH (CGAL)  through Testing/Benchmarks' cgal_decimate, when it is built
     each in its own subprocess (time = the decimation call only; peak memory = VmHWM of that
     subprocess, which includes the interpreter and the input mesh, and its increase over VmRSS
     just before the call),
  4. measures faces, compression ratio (output / input faces, thesis Table 4.1), exact distances
     with urbanmesh.vtkHausdorffCompare: input vertices -> output faces (the thesis' definition)
     and output vertices + face samples -> input faces, mean / RMS / max and % of the bounding-box
     diagonal; feature retention = fraction of the input's IsFeature=1 vertices whose distance to
     the output surface is below 0.5 x the features filter's mean spacing; file size of the
     output as a geometry-only binary PLY (vtkPLYWriter).
It writes to --out: results.csv, results.md (laid out like the thesis' Table 4.2, plus an
assessment), <scan>_error.png and <scan>_retention.png, <scan>_methods.png (side-by-side renders
at one budget, through xvfb-run when there is no display), and the meshes.

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
        pvpython evaluate.py [scans or folders] [--out DIR] [--quick] [--check] [--budgets ...]
"""
import argparse
import csv
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DATA = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "city3d"))
if not os.path.isdir(DEFAULT_DATA):
    DEFAULT_DATA = "/work/shared/data/city3d"
THESIS_BUDGETS = [0.35, 0.25, 0.15]
GH_LIKE_BUDGETS = [0.05, 0.03, 0.01]
QUICK_SCAN = "ahn3_00717.ply"
QUICK_BUDGETS = [0.15, 0.05]

# key -> (label, kind, options)
METHODS = {
    "um": ("UrbanMesh", "vtk", {"penalty": "additive", "scale": 1.0}),
    "um10": ("UrbanMesh x10", "vtk", {"penalty": "additive", "scale": 10.0}),
    "qem": ("UrbanMesh QEM", "vtk", {"penalty": "none"}),
    "gh": ("GH (VTK)", "vtk", {}),
    "cgal-lt": ("LT (CGAL)", "cgal", {"policy": "lt"}),
    "cgal-gh": ("GH (CGAL)", "cgal", {"policy": "gh"}),
}
METHOD_ORDER = ["gh", "cgal-gh", "cgal-lt", "qem", "um", "um10"]


def log(*args):
    print(*args, flush=True)


def proc_status_kb(key):
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


# ---------------------------------------------------------------------------------------------
# worker: one decimation in its own process
# ---------------------------------------------------------------------------------------------
def write_geometry_ply(poly, path):
    """Points (float32) and triangles only, binary PLY: the same file layout for every method."""
    import numpy as np
    from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkIOPLY import vtkPLYWriter

    xyz = np.ascontiguousarray(vtk_to_numpy(poly.GetPoints().GetData()), dtype=np.float32)
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(xyz, deep=True))
    geo = vtkPolyData()
    geo.SetPoints(pts)
    geo.SetPolys(poly.GetPolys())
    w = vtkPLYWriter()
    w.SetInputData(geo)
    w.SetFileName(path)
    w.SetFileTypeToBinary()
    if w.Write() != 1:
        raise RuntimeError("cannot write " + path)
    return os.path.getsize(path)


def run_worker(spec):
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

    reader = vtkXMLPolyDataReader()
    reader.SetFileName(spec["input"])
    reader.Update()
    mesh = reader.GetOutput()
    faces0 = mesh.GetNumberOfPolys()
    target = int(spec["target_faces"])
    label, kind, opts = METHODS[spec["method"]]
    if spec["method"] == "gh":
        from vtkmodules.vtkFiltersCore import vtkQuadricDecimation

        dec = vtkQuadricDecimation()
        dec.SetTargetReduction(1.0 - float(target) / faces0)
    else:
        import urbanmesh

        dec = urbanmesh.vtkFeaturePreservingDecimate()
        dec.SetTargetNumberOfFaces(target)
        dec.SetNumberOfThreads(int(spec.get("threads", 0)))
        if opts["penalty"] == "none":
            dec.SetFeaturePenaltyToNone()
        else:
            dec.SetFeaturePenaltyToAdditive()
            dec.SetPenaltyScale(opts["scale"])
            dec.SetInputArrayToProcess(
                0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "IsFeature")
    dec.SetInputData(mesh)
    try:  # reset VmHWM to the current RSS (Linux >= 4.0) so that it measures this call
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass
    rss0 = proc_status_kb("VmRSS")
    t0 = time.perf_counter()
    dec.Update()
    seconds = time.perf_counter() - t0
    hwm = proc_status_kb("VmHWM")
    out = dec.GetOutput()
    size = write_geometry_ply(out, spec["output"])
    return {"faces": out.GetNumberOfPolys(), "seconds": seconds, "peak_rss_kb": hwm,
            "rss_before_kb": rss0, "bytes": size}


def run_cgal(binary, policy, in_ply, out_ply, target):
    t0 = time.perf_counter()
    p = subprocess.run([binary, policy, in_ply, out_ply, str(int(target))],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise RuntimeError("cgal_decimate %s failed (%d): %s" % (policy, p.returncode,
                                                                 p.stderr.strip()[-400:]))
    kv = {}
    for line in p.stdout.splitlines():
        for tok in line.split():
            if "=" in tok:
                k, v = tok.split("=", 1)
                kv[k] = v
    # time = orienting the soup into a Surface_mesh + simplifying (what the VTK filters' Update
    # does too: build their structures, then collapse); reading and writing excluded
    seconds = float(kv.get("prep_s", 0)) + float(kv.get("simplify_s", wall))
    return {"seconds": seconds, "peak_rss_kb": int(kv.get("peak_rss_kb", -1)),
            "rss_before_kb": int(kv.get("rss_before_kb", -1)),
            "faces_reported": int(kv.get("out_faces", -1))}


def run_cgal_budget(binary, policy, in_ply, out_ply, target, tolerance=0.005, attempts=5):
    """cgal_decimate turns the face budget into an edge-count stop assuming interior collapses
    (3 edges, 2 faces); on trimmed meshes boundary collapses (2 edges, 1 face) make it stop
    above the budget. Correct the budget passed (secant steps) until the output is within
    `tolerance` of `target`; the figures are those of the last run."""
    passed, prev = target, None
    for _ in range(attempts):
        res = run_cgal(binary, policy, in_ply, out_ply, passed)
        faces = res["faces_reported"]
        res["passed_target"] = passed
        if faces < 0 or abs(faces - target) <= tolerance * target:
            break
        slope = 0.85  # faces removed per unit of budget passed, before any measurement
        if prev is not None and prev[0] != passed and prev[1] != faces:
            slope = max(0.3, min(1.5, float(faces - prev[1]) / (passed - prev[0])))
        prev = (passed, faces)
        passed = max(4, int(round(passed - (faces - target) / slope)))
    return res


def find_cgal(args):
    cands = []
    if args.cgal:
        cands.append(args.cgal)
    builds = [args.build_dir] if args.build_dir else []
    try:
        import urbanmesh

        # <build>/lib/python3/dist-packages/urbanmesh/__init__.py
        builds.append(os.path.abspath(os.path.join(os.path.dirname(urbanmesh.__file__),
                                                   "..", "..", "..", "..")))
    except Exception:
        pass
    for b in builds:
        cands += [os.path.join(b, "bin", "cgal_decimate"),
                  os.path.join(b, "Testing", "Benchmarks", "cgal_decimate")]
    w = shutil.which("cgal_decimate")
    if w:
        cands.append(w)
    for c in cands:
        if c and os.path.isfile(c) and os.access(c, os.X_OK):
            return c
    return None


_WORKER_PYTHON = []


def worker_python():
    """The interpreter for the workers: the first of /usr/bin/python3, this interpreter and
    pvpython that imports the same VTK (version) and urbanmesh. pvpython itself takes ~8 s to
    start here, a plain python3 with ParaView's vtkmodules well under 1 s."""
    if _WORKER_PYTHON:
        return list(_WORKER_PYTHON)
    from vtkmodules.vtkCommonCore import vtkVersion

    mine = vtkVersion.GetVTKVersion()
    probe = ("import vtkmodules.vtkFiltersCore, vtkmodules.vtkIOXML, urbanmesh; "
             "from vtkmodules.vtkCommonCore import vtkVersion; print(vtkVersion.GetVTKVersion())")
    cands = ["/usr/bin/python3", sys.executable, shutil.which("python3"), shutil.which("pvpython")]
    for c in cands:
        if not c or not os.path.isfile(c) or not os.access(c, os.X_OK):
            continue
        try:
            p = subprocess.run([c, "-c", probe], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, universal_newlines=True, timeout=120)
        except (OSError, subprocess.SubprocessError):
            continue
        if p.returncode == 0 and p.stdout.strip().splitlines()[-1:] == [mine]:
            _WORKER_PYTHON.append(c)
            log("workers run with %s (VTK %s)" % (c, mine))
            return [c]
    raise RuntimeError("no interpreter imports VTK %s and urbanmesh for the workers" % mine)


def spawn(args_list, env=None):
    p = subprocess.run(args_list, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                       universal_newlines=True, env=env)
    result = None
    for line in p.stdout.splitlines():
        if line.startswith("RESULT "):
            result = json.loads(line[7:])
    if p.returncode != 0 or result is None:
        raise RuntimeError("worker failed (%d): %s %s" % (p.returncode, p.stdout.strip()[-300:],
                                                         p.stderr.strip()[-600:]))
    return result


# ---------------------------------------------------------------------------------------------
# measurements
# ---------------------------------------------------------------------------------------------
def read_ply(path):
    from vtkmodules.vtkIOPLY import vtkPLYReader

    r = vtkPLYReader()
    r.SetFileName(path)
    r.Update()
    from vtkmodules.vtkCommonDataModel import vtkPolyData

    out = vtkPolyData()
    out.ShallowCopy(r.GetOutput())
    return out


def mean_spacing(cloud, neighbours=6, max_samples=20000):
    """Mean distance from a point to its `neighbours` nearest others (a subsample)."""
    from vtkmodules.vtkCommonCore import vtkIdList
    from vtkmodules.vtkCommonDataModel import vtkStaticPointLocator

    loc = vtkStaticPointLocator()
    loc.SetDataSet(cloud)
    loc.BuildLocator()
    n = cloud.GetNumberOfPoints()
    step = max(1, n // max_samples)
    ids = vtkIdList()
    total, count = 0.0, 0
    for i in range(0, n, step):
        p = cloud.GetPoint(i)
        loc.FindClosestNPoints(neighbours + 1, p, ids)
        for k in range(ids.GetNumberOfIds()):
            j = ids.GetId(k)
            if j == i:
                continue
            q = cloud.GetPoint(j)
            d = math.sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2)
            total += d
            count += 1
    return total / max(count, 1)


def compare(reference, is_feature, feature_radius, compared, threads):
    import numpy as np
    import urbanmesh
    from vtkmodules.util.numpy_support import vtk_to_numpy

    c = urbanmesh.vtkHausdorffCompare()
    c.SetReferenceData(reference)
    c.SetComparedData(compared)
    c.SetDirectionToReferenceToCompared()  # thesis: original vertices -> simplified faces
    c.SetNumberOfThreads(threads)
    c.Update()
    dist = vtk_to_numpy(c.GetOutput(0).GetPointData().GetArray("Distance"))
    if len(dist) != len(is_feature):
        raise RuntimeError("Distance array does not match the reference vertices")
    nfeat = int(is_feature.sum())
    retained = int(np.count_nonzero(dist[is_feature] < feature_radius))
    back = urbanmesh.vtkHausdorffCompare()
    back.SetReferenceData(reference)
    back.SetComparedData(compared)
    back.SetDirectionToComparedToReference()
    back.SetNumberOfFaceSamples(reference.GetNumberOfPoints())  # output vertices + samples
    back.SetNumberOfThreads(threads)
    back.Update()
    diag = c.GetReferenceDiagonal()
    m = {
        "ratio": c.GetCompressionRatio(),
        "r2c_mean": c.GetReferenceToComparedMean(),
        "r2c_rms": c.GetReferenceToComparedRMS(),
        "r2c_max": c.GetReferenceToComparedMax(),
        "c2r_mean": back.GetComparedToReferenceMean(),
        "c2r_rms": back.GetComparedToReferenceRMS(),
        "c2r_max": back.GetComparedToReferenceMax(),
        "diag": diag,
        "feature_vertices": nfeat,
        "features_retained": retained,
        "retention": retained / nfeat if nfeat else float("nan"),
    }
    m["hausdorff"] = max(m["r2c_max"], m["c2r_max"])
    for k in ("r2c_mean", "r2c_rms", "r2c_max", "c2r_mean", "c2r_rms", "c2r_max", "hausdorff"):
        m[k + "_pct"] = 100.0 * m[k] / diag if diag > 0 else float("nan")
    return m


# ---------------------------------------------------------------------------------------------
# one scan
# ---------------------------------------------------------------------------------------------
def reconstruct(scan, args):
    import urbanmesh
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    from vtkmodules.vtkIOPLY import vtkPLYReader

    r = vtkPLYReader()
    r.SetFileName(scan)
    r.Update()
    cloud = r.GetOutput()
    if cloud.GetNumberOfPoints() == 0:
        raise RuntimeError("no points in " + scan)
    b = cloud.GetBounds()
    extent = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
    spacing = mean_spacing(cloud)
    # finest Poisson cell (1.1 x extent / 2^depth) at about the point spacing, depth 9..10
    depth = args.depth or int(min(10, max(9, math.ceil(math.log2(1.1 * extent / spacing)))))
    trim = args.trim_factor * spacing
    log("  %s: %d points, extent %.1f m, mean spacing %.3f m -> Poisson depth %d, "
        "TrimDistance %.3f m (%.1f x spacing)" % (os.path.basename(scan),
                                                  cloud.GetNumberOfPoints(), extent, spacing,
                                                  depth, trim, args.trim_factor))
    poisson = urbanmesh.vtkPoissonSurface()
    poisson.SetInputData(cloud)
    poisson.SetDepth(depth)
    poisson.SetTrimDistance(trim)
    poisson.SetNumberOfThreads(args.threads)
    t0 = time.perf_counter()
    poisson.Update()
    t_poisson = time.perf_counter() - t0
    features = urbanmesh.vtkStructureTensorFeatures()
    features.SetInputConnection(poisson.GetOutputPort())
    features.SetNumberOfThreads(args.threads)
    t0 = time.perf_counter()
    features.Update()
    t_features = time.perf_counter() - t0
    mesh = vtkPolyData()
    mesh.DeepCopy(features.GetOutput())
    info = {"points": cloud.GetNumberOfPoints(), "extent": extent, "cloud_spacing": spacing,
            "depth": depth, "trim": trim, "poisson_s": t_poisson, "features_s": t_features,
            "mesh_spacing": features.GetUsedMeanSpacing(),
            "feature_vertices": features.GetNumberOfFeatures()}
    log("  mesh: %d vertices, %d faces (Poisson %.1f s); features: %d of %d vertices, mean "
        "spacing %.4f m (%.1f s)" % (mesh.GetNumberOfPoints(), mesh.GetNumberOfPolys(),
                                     t_poisson, info["feature_vertices"],
                                     mesh.GetNumberOfPoints(), info["mesh_spacing"],
                                     t_features))
    return mesh, info


def evaluate_scan(scan, args, cgal, rows):
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    name = os.path.splitext(os.path.basename(scan))[0]
    log("== %s" % name)
    mesh, info = reconstruct(scan, args)
    faces0 = mesh.GetNumberOfPolys()
    if faces0 == 0:
        raise RuntimeError("empty reconstruction for " + scan)
    work = os.path.join(args.out, "meshes", name)
    os.makedirs(work, exist_ok=True)
    in_vtp = os.path.join(work, "input.vtp")
    w = vtkXMLPolyDataWriter()
    w.SetInputData(mesh)
    w.SetFileName(in_vtp)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.Write()
    in_ply = os.path.join(work, "input.ply")
    in_bytes = write_geometry_ply(mesh, in_ply)
    is_feature = vtk_to_numpy(mesh.GetPointData().GetArray("IsFeature")) != 0
    radius = 0.5 * info["mesh_spacing"]
    outputs = {}
    for budget in args.budgets:
        target = int(round(budget * faces0))
        for key in args.methods:
            label, kind, opts = METHODS[key]
            if kind == "cgal" and not cgal:
                continue
            out_ply = os.path.join(work, "%s_%g.ply" % (key, budget))
            try:
                if kind == "vtk":
                    spec = {"method": key, "input": in_vtp, "output": out_ply,
                            "target_faces": target, "threads": args.threads}
                    if args.in_process:
                        res = run_worker(spec)
                    else:
                        res = spawn(worker_python() + [os.path.abspath(__file__), "--worker",
                                                       json.dumps(spec)])
                    out = read_ply(out_ply)
                else:
                    res = run_cgal_budget(cgal, opts["policy"], in_ply, out_ply, target)
                    out = read_ply(out_ply)
                    res["bytes"] = write_geometry_ply(out, out_ply)  # same writer for all
                    res["faces"] = out.GetNumberOfPolys()
                m = compare(mesh, is_feature, radius, out, args.threads)
            except Exception as e:  # one failing method must not stop the others
                log("  %-14s budget %-5g FAILED: %s" % (label, budget, e))
                rows.append({"model": name, "method": label, "key": key, "budget": budget,
                             "input_faces": faces0, "target_faces": target, "error": str(e)})
                continue
            row = {"model": name, "method": label, "key": key, "budget": budget,
                   "input_faces": faces0, "target_faces": target, "faces": res["faces"],
                   "budget_error_pct": 100.0 * (res["faces"] - target) / max(target, 1),
                   "seconds": res["seconds"], "peak_rss_mb": res["peak_rss_kb"] / 1024.0,
                   "rss_increase_mb": (res["peak_rss_kb"] - res["rss_before_kb"]) / 1024.0,
                   "bytes": res["bytes"], "input_bytes": in_bytes, "depth": info["depth"],
                   "trim": info["trim"], "mean_spacing": info["mesh_spacing"],
                   "error": ""}
            row.update(m)
            rows.append(row)
            outputs[(key, budget)] = out_ply
            log("  %-14s budget %-5g faces %8d (target %8d) ratio %6.2f%%  mean %.4f rms %.4f "
                "max %.4f | back mean %.4f max %.4f | retention %6.2f%%  %.2f s %.0f MB  %d B"
                % (label, budget, row["faces"], target, 100 * row["ratio"], row["r2c_mean"],
                   row["r2c_rms"], row["r2c_max"], row["c2r_mean"], row["c2r_max"],
                   100 * row["retention"], row["seconds"], row["peak_rss_mb"], row["bytes"]))
    return name, info, in_vtp, outputs


# ---------------------------------------------------------------------------------------------
# reports
# ---------------------------------------------------------------------------------------------
CSV_FIELDS = ["model", "method", "budget", "input_faces", "target_faces", "faces",
              "budget_error_pct", "ratio", "r2c_mean", "r2c_rms", "r2c_max", "c2r_mean",
              "c2r_rms", "c2r_max", "hausdorff", "diag", "r2c_mean_pct", "r2c_rms_pct",
              "r2c_max_pct", "c2r_mean_pct", "c2r_max_pct", "hausdorff_pct", "feature_vertices",
              "features_retained", "retention", "seconds", "peak_rss_mb", "rss_increase_mb",
              "bytes", "input_bytes", "depth", "trim", "mean_spacing", "error"]


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def ok_rows(rows):
    return [r for r in rows if not r.get("error")]


def assessment(rows):
    """Per model and budget: UrbanMesh vs GH (VTK) and LT (CGAL)."""
    lines = []
    good = ok_rows(rows)
    idx = {(r["model"], r["budget"], r["key"]): r for r in good}
    for model in list(dict.fromkeys(r["model"] for r in good)):
        for budget in sorted({r["budget"] for r in good if r["model"] == model}, reverse=True):
            um = idx.get((model, budget, "um"))
            gh = idx.get((model, budget, "gh"))
            lt = idx.get((model, budget, "cgal-lt"))
            if not um or not gh:
                continue
            s = "- %s at %g: UrbanMesh retention %.1f%% (GH %.1f%%" % (
                model, budget, 100 * um["retention"], 100 * gh["retention"])
            if lt:
                s += ", LT %.1f%%" % (100 * lt["retention"])
            s += "), mean %.2fx GH's" % (um["r2c_mean"] / gh["r2c_mean"]
                                        if gh["r2c_mean"] > 0 else float("nan"))
            um10 = idx.get((model, budget, "um10"))
            if um10:
                s += "; x10: retention %.1f%%, mean %.2fx GH's" % (
                    100 * um10["retention"],
                    um10["r2c_mean"] / gh["r2c_mean"] if gh["r2c_mean"] > 0 else float("nan"))
            verdict = []
            verdict.append("retention >= 95%%: %s" % ("yes" if um["retention"] >= 0.95 else "no"))
            verdict.append("mean <= 1.2x GH: %s" % ("yes" if um["r2c_mean"] <= 1.2 * gh["r2c_mean"]
                                                    else "no"))
            missed = ["%s %.2f%%" % (r["method"], 100 * r["ratio"]) for r in (um, gh, lt, um10)
                      if r and abs(r["faces"] - r["target_faces"]) > 0.01 * r["target_faces"]]
            if missed:
                verdict.append("budget missed by more than 1%: " + ", ".join(missed))
            lines.append(s + " [" + ", ".join(verdict) + "]")
    return lines


def write_markdown(rows, infos, path, cgal, args):
    good = ok_rows(rows)
    out = ["# UrbanMesh evaluation", "",
           "Compression ratio = output faces / input faces (thesis Table 4.1); Hausdorff mean and "
           "RMS = input vertices to output faces (thesis definition), in metres and as % of the "
           "input's bounding-box diagonal; Max (both ways) includes output vertices plus as many "
           "face samples as the input has vertices, against the input faces; retention = input "
           "feature vertices closer than 0.5 x mean spacing to the output surface.", ""]
    out.append("| model | input faces | depth | trim (m) | mesh mean spacing (m) | feature vertices |")
    out.append("|---|---|---|---|---|---|")
    for name, info in infos:
        out.append("| %s | %d | %d | %.3f | %.4f | %d |" % (
            name, info["faces"], info["depth"], info["trim"], info["mesh_spacing"],
            info["feature_vertices"]))
    out += ["", "| Model | Compression ratio | Mean | RMS | Method | Feature retention | "
            "Mean (% diag) | Max both ways | Faces | Time (s) | Peak RSS (MB) | RSS increase (MB) | "
            "PLY (bytes) |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = {k: i for i, k in enumerate(METHOD_ORDER)}
    for model in [n for n, _ in infos]:
        first = True
        budgets = sorted({r["budget"] for r in good if r["model"] == model}, reverse=True)
        for budget in budgets:
            rs = sorted([r for r in good if r["model"] == model and r["budget"] == budget],
                        key=lambda r: order.get(r["key"], 99))
            for r in rs:
                out.append("| %s | %.2f%% | %.4f | %.4f | %s | %.1f%% | %.4f%% | %.4f | %d | %.2f | "
                           "%.0f | %.0f | %d |" % (
                               model if first else "", 100 * r["ratio"], r["r2c_mean"],
                               r["r2c_rms"], r["method"], 100 * r["retention"],
                               r["r2c_mean_pct"], r["hausdorff"], r["faces"], r["seconds"],
                               r["peak_rss_mb"], r["rss_increase_mb"], r["bytes"]))
                first = False
    failed = [r for r in rows if r.get("error")]
    if failed:
        out += ["", "Failed runs:"]
        out += ["- %s %s at %g: %s" % (r["model"], r["method"], r["budget"], r["error"])
                for r in failed]
    if not cgal:
        out += ["", "CGAL peers skipped: cgal_decimate (Testing/Benchmarks) not found."]
    out += ["", "## Assessment (UrbanMesh = ADDITIVE penalty, PenaltyScale 1)", ""]
    out += assessment(rows) or ["(no UrbanMesh/GH pairs)"]
    out += ["", "Time: the decimation call only (VTK: Update(); CGAL: soup-to-mesh + simplify of "
            "the last run: cgal_decimate's budget is corrected until it lands within 0.5%%). "
            "Peak RSS: VmHWM of the process that ran the decimation (the Python worker with its "
            "interpreter and input mesh, VmHWM reset just before the call%s; cgal_decimate over "
            "its whole run); RSS increase: that peak minus VmRSS just before decimating." % (
                "; in-process run: the main process" if args.in_process else ""), ""]
    with open(path, "w") as f:
        f.write("\n".join(out))


def plot(rows, name, outdir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = [r for r in ok_rows(rows) if r["model"] == name]
    files = []
    for metric, ylabel, fname, scale in (
            ("r2c_mean_pct", "mean distance, input -> output (% of bbox diagonal)", "error", 1),
            ("retention", "feature retention (%)", "retention", 100)):
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for key in METHOD_ORDER:
            rs = sorted([r for r in good if r["key"] == key], key=lambda r: r["budget"])
            if not rs:
                continue
            ax.plot([100 * r["ratio"] for r in rs], [scale * r[metric] for r in rs], "o-",
                    label=METHODS[key][0])
        ax.set_xscale("log")
        ticks = sorted({100 * r["budget"] for r in good})
        ax.set_xticks(ticks)
        ax.set_xticklabels(["%g" % t for t in ticks])
        ax.minorticks_off()
        ax.set_xlabel("compression ratio = output / input faces (%)")
        ax.set_ylabel(ylabel)
        ax.set_title(name)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(outdir, "%s_%s.png" % (name, fname))
        fig.savefig(path, dpi=110)
        plt.close(fig)
        files.append(path)
    return files


def render(spec):
    """Side-by-side renders: the input (features in red) and each method's output, edges on."""
    from vtkmodules.vtkCommonColor import vtkNamedColors  # noqa: F401 (loads colour names)
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    from vtkmodules.vtkRenderingCore import (vtkActor, vtkPolyDataMapper, vtkRenderer,
                                             vtkRenderWindow, vtkTextActor,
                                             vtkWindowToImageFilter)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    import vtkmodules.vtkRenderingFreeType  # noqa: F401
    import vtkmodules.vtkInteractionStyle  # noqa: F401

    panels = [("input (features red), %d faces" % spec["input_faces"], spec["input"], True)]
    panels += [(label, path, False) for label, path in spec["outputs"]]
    size = 420
    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(size * len(panels), size)
    camera = None
    for i, (label, path, is_input) in enumerate(panels):
        if is_input:
            r = vtkXMLPolyDataReader()
            r.SetFileName(path)
            r.Update()
            poly = r.GetOutput()
        else:
            poly = read_ply(path)
        mapper = vtkPolyDataMapper()
        mapper.SetInputData(poly)
        actor = vtkActor()
        actor.SetMapper(mapper)
        if is_input and poly.GetPointData().GetArray("IsFeature"):
            from vtkmodules.vtkCommonCore import vtkLookupTable

            lut = vtkLookupTable()
            lut.SetNumberOfTableValues(2)
            lut.SetTableValue(0, 0.85, 0.85, 0.85, 1)
            lut.SetTableValue(1, 0.9, 0.1, 0.1, 1)
            lut.Build()
            mapper.SetScalarModeToUsePointFieldData()
            mapper.SelectColorArray("IsFeature")
            mapper.SetLookupTable(lut)
            mapper.SetScalarRange(0, 1)
            mapper.SetColorModeToMapScalars()  # uint8 would be taken as colours otherwise
            mapper.ScalarVisibilityOn()
        else:
            mapper.ScalarVisibilityOff()
            actor.GetProperty().SetColor(0.85, 0.85, 0.85)
            # edges show the triangle density; beyond ~8000 faces at this size they only blacken
            actor.GetProperty().SetEdgeVisibility(poly.GetNumberOfPolys() <= 8000)
            actor.GetProperty().SetEdgeColor(0.15, 0.15, 0.3)
            actor.GetProperty().SetLineWidth(0.6)
        ren = vtkRenderer()
        ren.SetViewport(i / len(panels), 0, (i + 1) / len(panels), 1)
        ren.SetBackground(1, 1, 1)
        ren.AddActor(actor)
        txt = vtkTextActor()
        txt.SetInput(label)
        txt.GetTextProperty().SetFontSize(15)
        txt.GetTextProperty().SetColor(0, 0, 0)
        txt.SetPosition(8, size - 26)
        ren.AddActor2D(txt)
        if camera is None:
            ren.ResetCamera()
            camera = ren.GetActiveCamera()
            camera.Elevation(-50)
            camera.Azimuth(30)
            camera.OrthogonalizeViewUp()
            ren.ResetCamera()
            camera.Zoom(1.3)
        else:
            ren.SetActiveCamera(camera)
        win.AddRenderer(ren)
    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.Update()
    w = vtkPNGWriter()
    w.SetInputConnection(grab.GetOutputPort())
    w.SetFileName(spec["png"])
    w.Write()
    return {"png": spec["png"]}


def render_scan(name, in_vtp, outputs, faces0, budget, args):
    labels = [(METHODS[k][0] + " (%g)" % budget, outputs[(k, budget)])
              for k in METHOD_ORDER if (k, budget) in outputs]
    if not labels:
        return None
    png = os.path.join(args.out, "%s_methods.png" % name)
    spec = {"input": in_vtp, "input_faces": faces0, "outputs": labels, "png": png}
    cmd = worker_python() + [os.path.abspath(__file__), "--render", json.dumps(spec)]
    if not os.environ.get("DISPLAY"):
        xvfb = shutil.which("xvfb-run")
        if not xvfb:
            log("  renders skipped: no DISPLAY and no xvfb-run")
            return None
        # -noreset: a server reset between two render windows would drop the second
        cmd = [xvfb, "-a", "-s", "-screen 0 3000x600x24 -noreset"] + cmd
    try:
        spawn(cmd)
    except Exception as e:
        log("  renders failed: %s" % e)
        return None
    return png


# ---------------------------------------------------------------------------------------------
# main
# ---------------------------------------------------------------------------------------------
def check(rows, cgal):
    problems = []
    good = ok_rows(rows)
    for r in rows:
        if r.get("error"):
            problems.append("%s %s at %g failed: %s" % (r["model"], r["method"], r["budget"],
                                                      r["error"]))
    for r in good:
        if abs(r["faces"] - r["target_faces"]) > 0.01 * r["target_faces"]:
            problems.append("%s %s at %g: %d faces, budget %d (more than 1%% off)" % (
                r["model"], r["method"], r["budget"], r["faces"], r["target_faces"]))
        for k in ("r2c_mean", "r2c_rms", "r2c_max", "c2r_mean", "c2r_rms", "c2r_max"):
            if not (isinstance(r[k], float) and math.isfinite(r[k]) and r[k] >= 0):
                problems.append("%s %s at %g: %s = %r" % (r["model"], r["method"], r["budget"],
                                                         k, r[k]))
    idx = {(r["model"], r["budget"], r["key"]): r for r in good}
    for (model, budget, key), r in idx.items():
        if key != "um":
            continue
        gh = idx.get((model, budget, "gh"))
        if gh is None:
            problems.append("%s at %g: no GH result to compare with" % (model, budget))
        elif r["retention"] < gh["retention"]:
            problems.append("%s at %g: UrbanMesh retention %.4f < GH's %.4f" % (
                model, budget, r["retention"], gh["retention"]))
    if not any(r["key"] == "um" for r in good):
        problems.append("no UrbanMesh result")
    return problems


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("inputs", nargs="*", help="scans (.ply) or folders of scans; default %s"
                   % DEFAULT_DATA)
    p.add_argument("--out", default="urbanmesh-evaluation", help="output folder")
    p.add_argument("--quick", action="store_true",
                   help="one small scan (%s, or the first input), budgets %s"
                   % (QUICK_SCAN, QUICK_BUDGETS))
    p.add_argument("--check", action="store_true",
                   help="fail (exit 1) unless every budget is met within 1%%, every distance is "
                   "finite and UrbanMesh's retention >= GH's")
    p.add_argument("--budgets", type=float, nargs="+",
                   help="face budgets as fractions of the input faces; default %s + %s"
                   % (THESIS_BUDGETS, GH_LIKE_BUDGETS))
    p.add_argument("--depth", type=int, default=0, help="Poisson depth (default: from spacing, 9-10)")
    p.add_argument("--trim-factor", type=float, default=2.5,
                   help="TrimDistance = this x the scan's mean spacing (default 2.5)")
    p.add_argument("--threads", type=int, default=0, help="threads for UrbanMesh filters (0: all)")
    p.add_argument("--methods", nargs="+", choices=list(METHODS), default=None,
                   help="methods to run (default all)")
    p.add_argument("--render-budget", type=float, default=None,
                   help="budget of the side-by-side renders (default 0.05 if run, else smallest)")
    p.add_argument("--no-render", action="store_true")
    p.add_argument("--cgal", help="path of cgal_decimate (default: searched in the build tree)")
    p.add_argument("--build-dir", help="UrbanMesh build tree (to find cgal_decimate)")
    p.add_argument("--in-process", action="store_true",
                   help="decimate in this process (peak RSS via VmHWM reset) instead of "
                   "one subprocess per decimation")
    p.add_argument("--worker", help=argparse.SUPPRESS)
    p.add_argument("--render", help=argparse.SUPPRESS)
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    if args.worker:
        print("RESULT " + json.dumps(run_worker(json.loads(args.worker))), flush=True)
        return 0
    if args.render:
        print("RESULT " + json.dumps(render(json.loads(args.render))), flush=True)
        return 0
    import urbanmesh  # noqa: F401  (fail early with a clear message)

    scans = []
    for item in (args.inputs or [DEFAULT_DATA]):
        if os.path.isdir(item):
            scans += sorted(glob.glob(os.path.join(item, "*.ply")))
        else:
            scans.append(item)
    if args.quick:
        small = [s for s in scans if os.path.basename(s) == QUICK_SCAN]
        scans = small[:1] or scans[:1]
        args.budgets = args.budgets or QUICK_BUDGETS
    args.budgets = args.budgets or (THESIS_BUDGETS + GH_LIKE_BUDGETS)
    args.methods = args.methods or list(METHODS)
    if not scans:
        log("no scans found")
        return 2
    os.makedirs(args.out, exist_ok=True)
    cgal = find_cgal(args) if any(METHODS[m][1] == "cgal" for m in args.methods) else None
    if cgal:
        log("CGAL peers through %s" % cgal)
    else:
        log("CGAL peers SKIPPED: cgal_decimate not found (build Testing/Benchmarks with "
            "libcgal-dev, or pass --cgal PATH)")
    log("budgets %s; methods %s; %s" % (args.budgets, ", ".join(METHODS[m][0] for m in args.methods),
                                       "in-process" if args.in_process
                                       else "one subprocess per decimation"))
    rows, infos, written = [], [], []
    t_start = time.perf_counter()
    for scan in scans:
        name, info, in_vtp, outputs = evaluate_scan(scan, args, cgal, rows)
        info["faces"] = next((r["input_faces"] for r in rows if r["model"] == name), 0)
        infos.append((name, info))
        write_csv(rows, os.path.join(args.out, "results.csv"))
        write_markdown(rows, infos, os.path.join(args.out, "results.md"), cgal, args)
        written += plot(rows, name, args.out)
        if not args.no_render:
            rb = args.render_budget
            if rb is None:
                rb = 0.05 if 0.05 in args.budgets else min(args.budgets)
            png = render_scan(name, in_vtp, outputs, info["faces"], rb, args)
            if png:
                written.append(png)
    log("")
    log("wrote %s" % os.path.abspath(os.path.join(args.out, "results.csv")))
    log("wrote %s" % os.path.abspath(os.path.join(args.out, "results.md")))
    for f in written:
        log("wrote %s" % os.path.abspath(f))
    log("meshes in %s" % os.path.abspath(os.path.join(args.out, "meshes")))
    log("total %.1f s" % (time.perf_counter() - t_start))
    for line in assessment(rows):
        log(line)
    if args.check:
        problems = check(rows, cgal)
        for p in problems:
            log("CHECK FAILED: " + p)
        if problems:
            return 1
        log("check passed: budgets within 1%, distances finite, UrbanMesh retention >= GH's")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
