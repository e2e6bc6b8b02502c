"""Reports of evaluate.py: the CSV, the markdown tables and assessment, the plots, --check."""
import csv
import math
import os

# key -> (label, kind, options)
METHODS = {
    # The filter's defaults: Lindstrom-Turk lazy, FeaturePenalty LINES, free line ends (the
    # lines derived from IsFeature and FeatureAngle 30).
    "umdef": ("UrbanMesh default", "vtk", {"penalty": "default"}),
    # The thesis' mode (the defaults until 20 December 2026): Garland-Heckbert + ADDITIVE.
    "um": ("UrbanMesh thesis", "vtk", {"penalty": "additive", "scale": 1.0, "cost": "gh"}),
    "um10": ("UrbanMesh thesis x10", "vtk", {"penalty": "additive", "scale": 10.0, "cost": "gh"}),
    "qem": ("UrbanMesh QEM", "vtk", {"penalty": "none", "cost": "gh"}),
    "gh": ("GH (VTK)", "vtk", {}),
    "cgal-lt": ("LT (CGAL)", "cgal", {"policy": "lt"}),
    "cgal-gh": ("GH (CGAL)", "cgal", {"policy": "gh"}),
}
METHOD_ORDER = ["gh", "cgal-gh", "cgal-lt", "qem", "um", "um10", "umdef"]

# The feature measures of vtkHausdorffCompare (input -> output): row key -> Statistics column.
FEATURE_COLUMNS = {
    "spacing_used": "FeatureSpacing",
    "crease_recall": "CreaseRecall", "crease_recall_wide": "CreaseRecallWide",
    "crease_samples": "CreaseSamples",
    "boundary_recall": "BoundaryRecall", "boundary_recall_wide": "BoundaryRecallWide",
    "boundary_samples": "BoundarySamples",
    "isfeature_recall": "FeatureRecall", "isfeature_recall_wide": "FeatureRecallWide",
    "isfeature_err_mean": "FeatureErrorMean", "isfeature_err_p95": "FeatureErrorP95",
    "isfeature_err_max": "FeatureErrorMax",
    "isfeature_ret_010": "FeatureRetention010", "isfeature_ret_025": "FeatureRetention025",
    "isfeature_ret_050": "FeatureRetention050",
    "crease_vertices": "CreaseVertices",
    "crease_vertex_err_mean": "CreaseVertexErrorMean", "crease_vertex_err_p95": "CreaseVertexErrorP95",
    "crease_vertex_err_max": "CreaseVertexErrorMax",
    "crease_vertex_ret_010": "CreaseVertexRetention010",
    "crease_vertex_ret_025": "CreaseVertexRetention025",
    "crease_vertex_ret_050": "CreaseVertexRetention050",
    "normal_dev_mean": "NormalDeviationMean", "normal_dev_p95": "NormalDeviationP95",
    "reference_crease_edges": "ReferenceCreaseEdges", "compared_crease_edges": "ComparedCreaseEdges",
    "reference_boundary_edges": "ReferenceBoundaryEdges",
    "compared_boundary_edges": "ComparedBoundaryEdges",
}

CSV_FIELDS = ["model", "method", "budget", "input_faces", "target_faces", "faces",
              "budget_error_pct", "ratio", "r2c_mean", "r2c_rms", "r2c_max", "c2r_mean",
              "c2r_rms", "c2r_max", "hausdorff", "diag", "r2c_mean_pct", "r2c_rms_pct",
              "r2c_max_pct", "c2r_mean_pct", "c2r_max_pct", "hausdorff_pct", "feature_vertices",
              "features_retained", "retention"] + list(FEATURE_COLUMNS) + [
              "seconds", "peak_rss_mb", "rss_increase_mb", "bytes", "input_bytes", "depth",
              "trim", "mean_spacing", "error"]


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow(r)


def ok_rows(rows):
    return [r for r in rows if not r.get("error")]


def _ratio(a, b):
    return a / b if b and b > 0 else float("nan")


def assessment(rows):
    """Per model and budget: UrbanMesh vs GH (VTK) and LT (CGAL)."""
    lines = []
    good = ok_rows(rows)
    idx = {(r["model"], r["budget"], r["key"]): r for r in good}
    for model in list(dict.fromkeys(r["model"] for r in good)):
        for budget in sorted({r["budget"] for r in good if r["model"] == model}, reverse=True):
            um = idx.get((model, budget, "umdef")) or idx.get((model, budget, "um"))
            gh = idx.get((model, budget, "gh"))
            lt = idx.get((model, budget, "cgal-lt"))
            qem = idx.get((model, budget, "qem"))
            if not um or not gh:
                continue
            s = "- %s at %g: crease recall %s %.2f, QEM %s, GH %.2f" % (
                model, budget, um["method"], um["crease_recall"],
                "%.2f" % qem["crease_recall"] if qem else "-", gh["crease_recall"])
            if lt:
                s += ", LT %.2f; mean %.2fx LT's, feature-vertex error %.2fx LT's, " \
                     "normal deviation %.2fx LT's" % (
                         lt["crease_recall"], _ratio(um["r2c_mean"], lt["r2c_mean"]),
                         _ratio(um["isfeature_err_mean"], lt["isfeature_err_mean"]),
                         _ratio(um["normal_dev_mean"], lt["normal_dev_mean"]))
            s += "; mean %.2fx GH's; retention (0.5 s) %.1f%% (GH %.1f%%)" % (
                _ratio(um["r2c_mean"], gh["r2c_mean"]), 100 * um["retention"],
                100 * gh["retention"])
            missed = ["%s %.2f%%" % (r["method"], 100 * r["ratio"]) for r in (um, gh, lt, qem)
                      if r and abs(r["faces"] - r["target_faces"]) > 0.01 * r["target_faces"]]
            if missed:
                s += " [budget missed by more than 1%: " + ", ".join(missed) + "]"
            lines.append(s)
    return lines


def versus_lt(rows):
    """One line per scan and budget: crease recall of LT and of our modes, and our mean distance,
    IsFeature error and normal deviation as multiples of LT's (the issue 16 goals' terms)."""
    good = ok_rows(rows)
    idx = {(r["model"], r["budget"], r["key"]): r for r in good}
    ours = [k for k in ("qem", "um", "um10", "umdef") if any(r["key"] == k for r in good)]
    head = ("| scan | budget | crease recall LT | " + " | ".join(
        "crease recall %s" % METHODS[k][0] for k in ours) + " | " + " | ".join(
        "%s mean / IsFeature error / normal dev. (x LT)" % METHODS[k][0] for k in ours) + " |")
    out = [head, "|" + "---|" * (3 + 2 * len(ours))]
    for model in list(dict.fromkeys(r["model"] for r in good)):
        for budget in sorted({r["budget"] for r in good if r["model"] == model}, reverse=True):
            lt = idx.get((model, budget, "cgal-lt"))
            if not lt:
                continue
            cells = [model, "%g%%" % (100 * budget), _f(lt["crease_recall"], "%.3f")]
            for k in ours:
                r = idx.get((model, budget, k))
                cells.append(_f(r["crease_recall"], "%.3f") if r else "-")
            for k in ours:
                r = idx.get((model, budget, k))
                cells.append("%.2f / %.2f / %.2f" % (
                    _ratio(r["r2c_mean"], lt["r2c_mean"]),
                    _ratio(r["isfeature_err_mean"], lt["isfeature_err_mean"]),
                    _ratio(r["normal_dev_mean"], lt["normal_dev_mean"])) if r else "-")
            out.append("| " + " | ".join(cells) + " |")
    return out if len(out) > 2 else ["(no LT results)"]


def _f(v, fmt):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt % v


def write_markdown(rows, infos, path, cgal, args):
    good = ok_rows(rows)
    out = ["# UrbanMesh evaluation", "",
           "Compression ratio = output faces / input faces (thesis Table 4.1); Hausdorff mean and "
           "RMS = input vertices to output faces (thesis definition), in metres and as % of the "
           "input's bounding-box diagonal; Max (both ways) includes output vertices plus as many "
           "face samples as the input has vertices, against the input faces; retention = input "
           "feature vertices closer than 0.5 x mean spacing to the output surface.", "",
           "Feature measures (vtkHausdorffCompare, lengths in s = the input mesh's mean edge "
           "length): crease recall = share of the crest samples of the input's creases (angle "
           ">= 30 deg over the faces within 1 s, every s/2) that lie within 0.25 s of a crease "
           "edge (>= 20 deg) of the output; IsFeature recall = the same for the input's IsFeature "
           "vertices (the input against itself gives its ceiling, in the first table); feature "
           "error = mean distance of the IsFeature vertices to the output; crease-vertex error = "
           "the same for the input's crest vertices; normal deviation = area-weighted mean angle "
           "between each input face normal and the normal of the output face closest to its "
           "centroid.", ""]
    out.append("| model | input faces | depth | trim (m) | mesh mean spacing (m) | edge spacing s (m) "
               "| feature vertices | crease samples | crest vertices | IsFeature recall of the "
               "input itself |")
    out.append("|---|---|---|---|---|---|---|---|---|---|")
    for name, info in infos:
        out.append("| %s | %d | %d | %.3f | %.4f | %s | %d | %s | %s | %s |" % (
            name, info["faces"], info["depth"], info["trim"], info["mesh_spacing"],
            _f(info.get("spacing_used"), "%.4f"), info["feature_vertices"],
            _f(info.get("crease_samples"), "%d"), _f(info.get("crease_vertices"), "%d"),
            _f(info.get("self_isfeature_recall"), "%.3f")))
    out += ["", "| Model | Compression ratio | Mean | RMS | Method | Crease recall (wide) | "
            "IsFeature recall | Feature error mean / p95 | Crease-vertex error mean | Normal dev. "
            "(deg) | Retention 0.1 / 0.25 / 0.5 s | Mean (% diag) | Max both ways | Faces | "
            "Time (s) | Peak RSS (MB) | PLY (bytes) |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    order = {k: i for i, k in enumerate(METHOD_ORDER)}
    for model in [n for n, _ in infos]:
        first = True
        budgets = sorted({r["budget"] for r in good if r["model"] == model}, reverse=True)
        for budget in budgets:
            rs = sorted([r for r in good if r["model"] == model and r["budget"] == budget],
                        key=lambda r: order.get(r["key"], 99))
            for r in rs:
                out.append(
                    "| %s | %.2f%% | %.4f | %.4f | %s | %s (%s) | %s | %s / %s | %s | %s | "
                    "%s / %s / %s | %.4f%% | %.4f | %d | %.2f | %.0f | %d |" % (
                        model if first else "", 100 * r["ratio"], r["r2c_mean"], r["r2c_rms"],
                        r["method"], _f(r["crease_recall"], "%.3f"),
                        _f(r["crease_recall_wide"], "%.3f"), _f(r["isfeature_recall"], "%.3f"),
                        _f(r["isfeature_err_mean"], "%.4f"), _f(r["isfeature_err_p95"], "%.4f"),
                        _f(r["crease_vertex_err_mean"], "%.4f"), _f(r["normal_dev_mean"], "%.2f"),
                        _f(r["isfeature_ret_010"], "%.2f"), _f(r["isfeature_ret_025"], "%.2f"),
                        _f(r["isfeature_ret_050"], "%.2f"), r["r2c_mean_pct"], r["hausdorff"],
                        r["faces"], r["seconds"], r["peak_rss_mb"], r["bytes"]))
                first = False
    failed = [r for r in rows if r.get("error")]
    if failed:
        out += ["", "Failed runs:"]
        out += ["- %s %s at %g: %s" % (r["model"], r["method"], r["budget"], r["error"])
                for r in failed]
    if not cgal:
        out += ["", "CGAL peers skipped: cgal_decimate (Testing/Benchmarks) not found."]
    out += ["", "## Against Lindstrom-Turk (CGAL)", ""] + versus_lt(rows)
    out += ["", "## Assessment (UrbanMesh default, else the thesis' ADDITIVE mode, against the peers)", ""]
    out += assessment(rows) or ["(no UrbanMesh/GH pairs)"]
    out += ["", "Time: the decimation call only (VTK: Update(); CGAL: soup-to-mesh + simplify of "
            "the last run: cgal_decimate's budget is corrected until it lands within 0.5%%). "
            "Peak RSS: VmHWM of the process that ran the decimation (the Python worker with its "
            "interpreter and input mesh, VmHWM reset just before the call%s; cgal_decimate over "
            "its whole run)." % ("; in-process run: the main process" if args.in_process else ""),
            ""]
    with open(path, "w") as f:
        f.write("\n".join(out))


PLOTS = (
    ("r2c_mean_pct", "mean distance, input -> output (% of bbox diagonal)", "error", 1),
    ("retention", "feature retention, 0.5 spacing (%)", "retention", 100),
    ("crease_recall", "crease recall (% of crest samples within 0.25 s)", "crease_recall", 100),
    ("normal_dev_mean", "normal deviation, area-weighted mean (deg)", "normal_deviation", 1),
    ("isfeature_err_mean", "IsFeature vertices' mean distance to the output (m)",
     "feature_error", 1),
)


def plot(rows, name, outdir):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    good = [r for r in ok_rows(rows) if r["model"] == name]
    files = []
    for metric, ylabel, fname, scale in PLOTS:
        fig, ax = plt.subplots(figsize=(6.5, 4.5))
        for key in METHOD_ORDER:
            rs = sorted([r for r in good if r["key"] == key and r.get(metric) is not None],
                        key=lambda r: r["budget"])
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


def check(rows, cgal):
    """--check: every run succeeded, met its budget within 1%, gave finite distances and
    feature measures in range; UrbanMesh's retention is at least GH (VTK)'s."""
    problems = []
    good = ok_rows(rows)
    for r in rows:
        if r.get("error"):
            problems.append("%s %s at %g failed: %s" % (r["model"], r["method"], r["budget"],
                                                      r["error"]))
    for r in good:
        where = "%s %s at %g" % (r["model"], r["method"], r["budget"])
        if abs(r["faces"] - r["target_faces"]) > 0.01 * r["target_faces"]:
            problems.append("%s: %d faces, budget %d (more than 1%% off)" % (
                where, r["faces"], r["target_faces"]))
        for k in ("r2c_mean", "r2c_rms", "r2c_max", "c2r_mean", "c2r_rms", "c2r_max",
                  "normal_dev_mean", "isfeature_err_mean", "crease_vertex_err_mean"):
            if not (isinstance(r[k], float) and math.isfinite(r[k]) and r[k] >= 0):
                problems.append("%s: %s = %r" % (where, k, r[k]))
        for k in ("crease_recall", "isfeature_recall", "isfeature_ret_050"):
            if not (isinstance(r[k], float) and 0 <= r[k] <= 1):
                problems.append("%s: %s = %r (not in [0, 1])" % (where, k, r[k]))
    idx = {(r["model"], r["budget"], r["key"]): r for r in good}
    for (model, budget, key), r in idx.items():
        if key not in ("um", "umdef"):
            continue
        gh = idx.get((model, budget, "gh"))
        if gh is None:
            problems.append("%s at %g: no GH result to compare with" % (model, budget))
        elif r["retention"] < gh["retention"]:
            problems.append("%s at %g: %s retention %.4f < GH's %.4f" % (
                model, budget, r["method"], r["retention"], gh["retention"]))
    if not any(r["key"] in ("um", "umdef") for r in good):
        problems.append("no UrbanMesh result")
    return problems
