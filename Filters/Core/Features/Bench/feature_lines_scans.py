"""Feature lines on real scans (not a test): reconstructs each scan as Examples/Evaluation/
evaluate.py does (trimmed vtkPoissonSurface, depth and trim from the point spacing), runs
vtkStructureTensorFeatures without and with ExtractFeatureLines, prints lines, line edges, corners
and the times, and writes <out>/<scan>_mesh.vtp, <scan>_lines.vtp (port 0 and port 1) and
<scan>_corners.vtp (the IsCorner points as vertices, for pictures).

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
        pvpython feature_lines_scans.py scan.ply [...] [--out DIR] [--threads N]

The extraction time is the difference of the two runs (the detector runs in both), so it
includes the triangle copy of the adapter.
"""
import argparse
import os
import sys
import time
import types

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.normpath(os.path.join(HERE, "..", "..", "..", "..", "Examples", "Evaluation")))
import evaluate  # noqa: E402  (reconstruct(): the evaluation's own reconstruction)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("scans", nargs="+")
    p.add_argument("--out", default="feature_lines_out")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--repeat", type=int, default=3, help="runs of each timing, the median is printed")
    a = p.parse_args()
    import urbanmesh
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    os.makedirs(a.out, exist_ok=True)
    args = types.SimpleNamespace(depth=0, trim_factor=2.5, threads=a.threads)
    for scan in a.scans:
        mesh, info = evaluate.reconstruct(scan, args)
        f = urbanmesh.vtkStructureTensorFeatures()
        f.SetInputData(mesh)
        f.SetNumberOfThreads(a.threads)
        times = {}
        for lines in (0, 1):
            f.SetExtractFeatureLines(lines)
            ts = []
            for _ in range(a.repeat):
                f.Modified()
                t0 = time.perf_counter()
                f.Update()
                ts.append(time.perf_counter() - t0)
            times[lines] = sorted(ts)[len(ts) // 2]
        name = os.path.splitext(os.path.basename(scan))[0]
        print("%s: %d vertices, %d faces, %d feature vertices; %d lines, %d line edges, %d corners;"
              " features alone %.2f s, with lines %.2f s -> extraction %.2f s (median of %d)" % (
                  name, mesh.GetNumberOfPoints(), mesh.GetNumberOfPolys(), f.GetNumberOfFeatures(),
                  f.GetNumberOfFeatureLines(), f.GetNumberOfFeatureLineEdges(),
                  f.GetNumberOfCorners(), times[0], times[1], times[1] - times[0], a.repeat),
              flush=True)
        lines = f.GetOutput(1)
        corner = lines.GetPointData().GetArray("IsCorner")
        corners = vtkPolyData()
        pts = vtkPoints()
        verts = vtkCellArray()
        for i in range(lines.GetNumberOfPoints()):
            if corner.GetValue(i):
                verts.InsertNextCell(1)
                verts.InsertCellPoint(pts.InsertNextPoint(lines.GetPoint(i)))
        corners.SetPoints(pts)
        corners.SetVerts(verts)
        for data, suffix in ((f.GetOutput(0), "mesh"), (lines, "lines"), (corners, "corners")):
            w = vtkXMLPolyDataWriter()
            w.SetInputData(data)
            w.SetFileName(os.path.join(a.out, "%s_%s.vtp" % (name, suffix)))
            w.Write()


if __name__ == "__main__":
    main()
