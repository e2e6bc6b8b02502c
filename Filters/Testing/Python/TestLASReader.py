"""vtkUrbanMeshLASReader from Python, and (given --plugin, under pvpython) ParaView's
OpenDataFile('x.las') through the plugin's ReaderFactory hint, with the XML defaults.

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


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", help="UrbanMesh.so: also test OpenDataFile in ParaView")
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
    os.remove(path)


if __name__ == "__main__":
    main()
