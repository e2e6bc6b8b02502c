"""UrbanMesh evaluation (issue 7): UrbanMesh's feature-preserving decimation against its peers.

For every scan (default: every *.ply in ../shared/data/city3d/) it
  1. reconstructs a trimmed mesh with urbanmesh.vtkPoissonSurface (depth and trim distance chosen
     from the scan's point spacing, printed),
  2. marks feature vertices with urbanmesh.vtkStructureTensorFeatures,
  3. decimates that SAME mesh to every face budget (fractions of the input faces) with
       UrbanMesh default vtkFeaturePreservingDecimate with its defaults (Lindstrom-Turk lazy,
                         FeaturePenalty LINES from IsFeature, free line ends)
       UrbanMesh thesis  the same filter, Garland-Heckbert + ADDITIVE penalty (thesis eq. 4.5)
       UrbanMesh thesis x10  the same with PenaltyScale 10
       UrbanMesh QEM     Garland-Heckbert with FeaturePenalty NONE (plain quadric edge collapse)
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
     output as a geometry-only binary PLY (vtkPLYWriter); the feature measures of
     vtkHausdorffCompare (lengths in s = the input mesh's mean edge length): crease recall
     (crest samples of the input's creases within 0.25 s of an output crease edge), IsFeature
     recall, feature-vertex error (IsFeature and crest vertices: mean, p95, max), retention at
     0.1/0.25/0.5 s, normal deviation.
It writes to --out: results.csv, results.md (laid out like the thesis' Table 4.2, plus an
assessment), <scan>_error.png, <scan>_retention.png, <scan>_crease_recall.png, <scan>_normal_deviation.png,
<scan>_feature_error.png, <scan>_methods.png (side-by-side renders
at one budget, through xvfb-run when there is no display), and the meshes.

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
        pvpython evaluate.py [scans or folders] [--out DIR] [--quick] [--check] [--budgets ...]
            [--reuse]

Modules: eval_measure.py (I/O, spacing, the comparisons), eval_report.py (CSV, markdown, plots,
--check), eval_render.py (the side-by-side renders).
"""
import argparse
import glob
import json
import math
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Testing",
                                "Benchmarks"))
import um_process_stats  # noqa: E402
from eval_measure import Comparer, mean_spacing, read_ply, write_geometry_ply  # noqa: E402
from eval_report import (METHODS, METHOD_ORDER, check, plot, write_csv,  # noqa: E402
                         write_markdown, assessment)

HERE = os.path.dirname(os.path.abspath(__file__))
DEFAULT_DATA = os.path.normpath(os.path.join(HERE, "..", "..", "..", "shared", "data", "city3d"))
if not os.path.isdir(DEFAULT_DATA):
    DEFAULT_DATA = "/work/shared/data/city3d"
THESIS_BUDGETS = [0.35, 0.25, 0.15]
GH_LIKE_BUDGETS = [0.05, 0.03, 0.01]
QUICK_SCAN = "ahn3_00717.ply"
QUICK_BUDGETS = [0.15, 0.05]

def compare(reference, is_feature, feature_radius, compared, threads):
    """One comparison with a fresh Comparer (the steering scripts in Testing/Benchmarks call it)."""
    return Comparer(reference, is_feature, feature_radius, threads).measure(compared)


def log(*args):
    print(*args, flush=True)


# ---------------------------------------------------------------------------------------------
# worker: one decimation in its own process
# ---------------------------------------------------------------------------------------------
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
        if opts.get("cost") == "gh":
            dec.SetCostFunctionToGarlandHeckbert()
        if opts["penalty"] == "none":
            dec.SetFeaturePenaltyToNone()
        elif opts["penalty"] == "additive":
            dec.SetFeaturePenaltyToAdditive()
            dec.SetPenaltyScale(opts["scale"])
        # "default": every other setting as the class has it (LT lazy, LINES, free line ends).
        dec.SetInputArrayToProcess(
            0, 0, 0, vtkDataObject.FIELD_ASSOCIATION_POINTS, "IsFeature")
    dec.SetInputData(mesh)
    um_process_stats.reset_peak()  # VmHWM := current RSS, so that it measures this call
    rss0 = um_process_stats.rss_kb()
    t0 = time.perf_counter()
    dec.Update()
    seconds = time.perf_counter() - t0
    hwm = um_process_stats.peak_rss_kb()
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
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    name = os.path.splitext(os.path.basename(scan))[0]
    log("== %s" % name)
    work = os.path.join(args.out, "meshes", name)
    os.makedirs(work, exist_ok=True)
    in_vtp = os.path.join(work, "input.vtp")
    in_ply = os.path.join(work, "input.ply")
    info_json = os.path.join(work, "input.json")
    if args.reuse and all(os.path.isfile(f) for f in (in_vtp, in_ply, info_json)):
        from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

        reader = vtkXMLPolyDataReader()
        reader.SetFileName(in_vtp)
        reader.Update()
        mesh = reader.GetOutput()
        with open(info_json) as f:
            info = json.load(f)
        in_bytes = os.path.getsize(in_ply)
        log("  reused %s (%d faces)" % (in_vtp, mesh.GetNumberOfPolys()))
    else:
        mesh, info = reconstruct(scan, args)
        w = vtkXMLPolyDataWriter()
        w.SetInputData(mesh)
        w.SetFileName(in_vtp)
        w.SetDataModeToAppended()
        w.EncodeAppendedDataOff()
        w.Write()
        in_bytes = write_geometry_ply(mesh, in_ply)
        with open(info_json, "w") as f:
            json.dump(info, f)
    faces0 = mesh.GetNumberOfPolys()
    if faces0 == 0:
        raise RuntimeError("empty reconstruction for " + scan)
    is_feature = vtk_to_numpy(mesh.GetPointData().GetArray("IsFeature")) != 0
    radius = 0.5 * info["mesh_spacing"]
    comparer = Comparer(mesh, is_feature, radius, args.threads)
    t0 = time.perf_counter()
    ceiling = comparer.features(mesh)  # the input against itself: the ceilings
    info.update({"spacing_used": ceiling["spacing_used"],
                 "crease_samples": ceiling["crease_samples"],
                 "crease_vertices": ceiling["crease_vertices"],
                 "self_isfeature_recall": ceiling["isfeature_recall"]})
    log("  feature measures of the input: spacing s %.4f m, %d crease samples, %d crest vertices, "
        "IsFeature recall of the input itself %.3f (%.1f s)" % (
            info["spacing_used"], info["crease_samples"], info["crease_vertices"],
            info["self_isfeature_recall"], time.perf_counter() - t0))
    outputs = {}
    for budget in args.budgets:
        target = int(round(budget * faces0))
        for key in args.methods:
            label, kind, opts = METHODS[key]
            if kind == "cgal" and not cgal:
                continue
            out_ply = os.path.join(work, "%s_%g.ply" % (key, budget))
            res_json = out_ply + ".json"
            try:
                if args.reuse and os.path.isfile(out_ply) and os.path.isfile(res_json):
                    with open(res_json) as f:
                        res = json.load(f)
                    out = read_ply(out_ply)
                elif kind == "vtk":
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
                if not (args.reuse and os.path.isfile(res_json)):
                    with open(res_json, "w") as f:
                        json.dump(res, f)
                m = comparer.measure(out)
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
                "max %.4f | back max %.4f | retention %6.2f%% crease recall %.3f IsFeature recall %.3f "
                "feature error %.4f normal dev %.2f | %.2f s %.0f MB"
                % (label, budget, row["faces"], target, 100 * row["ratio"], row["r2c_mean"],
                   row["r2c_rms"], row["r2c_max"], row["c2r_max"], 100 * row["retention"],
                   row["crease_recall"], row["isfeature_recall"], row["isfeature_err_mean"],
                   row["normal_dev_mean"], row["seconds"], row["peak_rss_mb"]))
    return name, info, in_vtp, outputs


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
    p.add_argument("--reuse", action="store_true",
                   help="reuse the input mesh and the decimated meshes (with their time and "
                   "memory figures) found in --out/meshes from an earlier run; only measure")
    p.add_argument("--worker", help=argparse.SUPPRESS)
    p.add_argument("--render", help=argparse.SUPPRESS)
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    if args.worker:
        print("RESULT " + json.dumps(run_worker(json.loads(args.worker))), flush=True)
        return 0
    if args.render:
        from eval_render import render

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
