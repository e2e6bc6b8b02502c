"""vtkUrbanMeshLASReader from Python, and (given --plugin, under pvpython) ParaView's
OpenDataFile('x.las') through the plugin's ReaderFactory hint, with the XML defaults; given
--interop and --scan also OpenDataFile('x.laz'): a LAZ (point format 3) made from a scan by the
core's um_las_interop_files must read through the plugin to the points of its LAS twin.

The LAS 1.2 file (point format 1) is built here byte by byte with struct, independently of the
C++ writer: 600 points, class 6 for every third point, 2 otherwise."""
import argparse
import os
import struct
import sys
import tempfile

N = 600


def write_las(path):
    header = bytearray(227)
    header[0:4] = b"LASF"
    header[24], header[25] = 1, 2
    struct.pack_into("<HIIBHI", header, 94, 227, 227, 0, 1, 28, N)
    struct.pack_into("<3d", header, 131, 0.01, 0.01, 0.01)
    struct.pack_into("<3d", header, 155, 120000.0, 480000.0, 0.0)
    xs = [120000.0 + 0.01 * i for i in range(N)]
    struct.pack_into("<6d", header, 179, max(xs), min(xs), 480000.0 + 0.01 * (N - 1), 480000.0,
                     0.05 * (N - 1), 0.0)
    body = bytearray()
    for i in range(N):
        body += struct.pack("<iiiHBBbBHd", i, i, 5 * i, 7 * i, 1 | (1 << 3),
                            6 if i % 3 == 0 else 2, 0, 0, 0, 1000.0 + i)
    with open(path, "wb") as f:
        f.write(header + body)


def check(ok, what):
    if not ok:
        print("FAILED:", what)
        sys.exit(1)


def check_laz(simple, interop, scan):
    import subprocess
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from paraview import servermanager
    folder = tempfile.mkdtemp(prefix="um_laz_py_")
    subprocess.run([interop, scan, folder], check=True, stdout=subprocess.DEVNULL)
    clouds = {}
    for ext in ("las", "laz"):
        src = simple.OpenDataFile(os.path.join(folder, "f3." + ext))
        check(src is not None, "OpenDataFile found no reader for .%s" % ext)
        check(src.GetXMLName() == "UrbanMeshLASReader", ".%s reader is %s" % (ext, src.GetXMLName()))
        src.Recentre = 0
        src.UpdatePipeline()
        data = servermanager.Fetch(src)
        clouds[ext] = (vtk_to_numpy(data.GetPoints().GetData()).copy(),
                       vtk_to_numpy(data.GetPointData().GetArray("Classification")).copy(),
                       vtk_to_numpy(data.GetPointData().GetArray("RGB")).copy())
        src.Classes = "6"
        src.UpdatePipeline()
        clouds[ext + "6"] = src.GetDataInformation().GetNumberOfPoints()
        simple.Delete(src)
    las, laz = clouds["las"], clouds["laz"]
    check(len(las[0]) > 1000 and las[0].shape == laz[0].shape, "f3.laz: %s points, f3.las: %s"
          % (laz[0].shape, las[0].shape))
    check((las[0] == laz[0]).all(), "f3.laz points differ from f3.las")
    check((las[1] == laz[1]).all() and (las[2] == laz[2]).all(), "f3.laz classes/RGB differ")
    check(0 < clouds["laz6"] == clouds["las6"] < len(las[0]), "Classes 6 of f3.laz: %d, of f3.las: %d"
          % (clouds["laz6"], clouds["las6"]))
    print("OpenDataFile('f3.laz') through the plugin: %d points, as f3.las: ok" % len(laz[0]))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", help="UrbanMesh.so: also test OpenDataFile in ParaView")
    parser.add_argument("--interop", help="um_las_interop_files: with --plugin, also a .laz")
    parser.add_argument("--scan", help="PLY scan for --interop")
    args = parser.parse_args()
    path = os.path.join(tempfile.mkdtemp(prefix="um_las_py_"), "cloud.las")
    write_las(path)

    from urbanmesh import vtkUrbanMeshLASReader
    reader = vtkUrbanMeshLASReader()
    reader.SetFileName(path)
    reader.Update()
    out = reader.GetOutput()
    check(out.GetNumberOfPoints() == N, "wrapped reader: %d points" % out.GetNumberOfPoints())
    cls = out.GetPointData().GetArray("Classification")
    check(cls.GetValue(3) == 6 and cls.GetValue(4) == 2, "classes")
    check(out.GetPointData().GetArray("GpsTime").GetValue(10) == 1010.0, "GpsTime")
    check(out.GetPointData().GetArray("RGB") is None, "format 1 has no RGB")
    offset = reader.GetOffset()
    x = out.GetPoint(200)[0] + offset[0]
    check(abs(x - 120002.0) < 1e-4, "x of point 200 is %r" % x)
    reader.SetClasses("6")
    reader.Update()
    check(reader.GetOutput().GetNumberOfPoints() == N // 3, "Classes 6")
    print("wrapped vtkUrbanMeshLASReader: ok")

    if args.plugin:
        from paraview import simple
        simple.LoadPlugin(args.plugin, ns=globals())
        src = simple.OpenDataFile(path)
        check(src is not None, "OpenDataFile found no reader for .las")
        check(src.GetXMLName() == "UrbanMeshLASReader", "reader is %s" % src.GetXMLName())
        check(src.Classes == "" and src.Recentre == 1 and src.UseBounds == 0, "XML defaults")
        src.UpdatePipeline()
        info = src.GetDataInformation()
        check(info.GetNumberOfPoints() == N, "OpenDataFile: %d points" % info.GetNumberOfPoints())
        check("Classification" in src.PointData.keys(), "Classification array in ParaView")
        src.Classes = "6"
        src.UpdatePipeline()
        check(src.GetDataInformation().GetNumberOfPoints() == N // 3, "Classes 6 in ParaView")
        print("OpenDataFile('cloud.las') through the plugin: ok")
        if args.interop and args.scan and os.path.exists(args.scan):
            check_laz(simple, args.interop, args.scan)
    os.remove(path)


if __name__ == "__main__":
    main()
