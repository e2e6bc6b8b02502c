"""Measurements of evaluate.py: mesh I/O, the scan's point spacing, and the comparison of an
output with the input through urbanmesh.vtkHausdorffCompare (distances both ways and the feature
measures)."""
import math
import os
import sys

from eval_report import FEATURE_COLUMNS

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Testing",
                                "Benchmarks"))
from um_vtk_io import read_ply  # noqa: E402,F401  (evaluate.py and eval_render.py import it here)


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


class Comparer:
    """Compares outputs with one input. The input -> output filter computes the feature measures
    too and keeps its analysis of the input's creases between outputs (vtkHausdorffCompare
    caches it while the reference is unchanged); the output -> input one samples the output's
    vertices plus as many face samples as the input has vertices."""

    def __init__(self, reference, is_feature, feature_radius, threads):
        import urbanmesh

        self.reference = reference
        self.is_feature = is_feature
        self.feature_radius = feature_radius
        self.forward = urbanmesh.vtkHausdorffCompare()
        self.forward.SetReferenceData(reference)
        self.forward.SetDirectionToReferenceToCompared()  # thesis: input vertices -> output faces
        self.forward.SetNumberOfThreads(threads)
        self.forward.ComputeFeatureMeasuresOn()
        self.back = urbanmesh.vtkHausdorffCompare()
        self.back.SetReferenceData(reference)
        self.back.SetDirectionToComparedToReference()
        self.back.SetNumberOfFaceSamples(reference.GetNumberOfPoints())
        self.back.SetNumberOfThreads(threads)
        self.back.ComputeFeatureMeasuresOff()

    def features(self, compared):
        """The feature columns only (e.g. of the input against itself: the ceilings)."""
        self.forward.SetComparedData(compared)
        self.forward.Update()
        table = self.forward.GetOutputDataObject(2)
        out = {}
        for key, column in FEATURE_COLUMNS.items():
            col = table.GetColumnByName(column)
            out[key] = float(col.GetValue(0)) if col is not None else float("nan")
        return out

    def measure(self, compared):
        import numpy as np
        from vtkmodules.util.numpy_support import vtk_to_numpy

        m = self.features(compared)
        c = self.forward
        dist = vtk_to_numpy(c.GetOutput(0).GetPointData().GetArray("Distance"))
        if len(dist) != len(self.is_feature):
            raise RuntimeError("Distance array does not match the reference vertices")
        nfeat = int(self.is_feature.sum())
        retained = int(np.count_nonzero(dist[self.is_feature] < self.feature_radius))
        self.back.SetComparedData(compared)
        self.back.Update()
        back = self.back
        diag = c.GetReferenceDiagonal()
        m.update({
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
        })
        m["hausdorff"] = max(m["r2c_max"], m["c2r_max"])
        for k in ("r2c_mean", "r2c_rms", "r2c_max", "c2r_mean", "c2r_rms", "c2r_max",
                  "hausdorff"):
            m[k + "_pct"] = 100.0 * m[k] / diag if diag > 0 else float("nan")
        return m
