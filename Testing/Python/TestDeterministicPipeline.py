"""The same input gives the same output in every flavour (ParaView's VTK 9.2 and stock VTK 9.1)
and for any thread count: `urbanmesh pipeline` on its synthetic building writes five files;
the md5 of the data each holds (points, faces, point, cell and field arrays, with their types,
read back with VTK's readers, so file headers that differ between VTK versions do not count)
must equal the values stored in DeterministicPipeline.md5, with 2 threads and with 1.

When an intended change of the algorithms changes the outputs, write the new values with
--update (in one flavour), check them in the other, and say in the commit what changed.
Runs under /usr/bin/python3 (either flavour's vtkmodules) or pvpython."""
import argparse
import hashlib
import os
import shutil
import struct
import subprocess
import sys

from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader

# Small enough for a unit test (a few seconds), large enough that every stage does real work.
PIPELINE = ["pipeline", "--depth", "6", "-q"]
OUTPUTS = ["building_scan.ply", "building_reconstructed.ply", "building_features.vtp",
           "building_decimated.ply", "building_distances.vtp"]
DIGESTED = {}  # path -> the arrays that went into its digest (printed on a mismatch)


def array_digest(h, arr):
    h.update(("%s %s %d %d\n" % (arr.GetName(), arr.GetDataTypeAsString(),
                                 arr.GetNumberOfComponents(), arr.GetNumberOfTuples())).encode())
    if arr.IsA("vtkDataArray"):
        h.update(bytes(memoryview(arr)))
    else:
        for i in range(arr.GetNumberOfValues()):
            h.update(str(arr.GetVariantValue(i).ToString()).encode() + b"\0")


def ids_digest(h, label, arr):
    """Connectivity and offsets as int64, whatever the storage width of the reader."""
    n = arr.GetNumberOfValues()
    h.update(("%s %d\n" % (label, n)).encode())
    h.update(struct.pack("<%dq" % n, *(int(arr.GetValue(i)) for i in range(n))))


def data_digest(path):
    reader = vtkPLYReader() if path.endswith(".ply") else vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    h = hashlib.md5()
    names = []
    if poly.GetPoints() is not None:
        array_digest(h, poly.GetPoints().GetData())
    for label, cells in (("verts", poly.GetVerts()), ("polys", poly.GetPolys()),
                         ("lines", poly.GetLines()), ("strips", poly.GetStrips())):
        if cells is not None and cells.GetNumberOfCells():
            ids_digest(h, label + " offsets", cells.GetOffsetsArray())
            ids_digest(h, label + " connectivity", cells.GetConnectivityArray())
    for label, attrs in (("point", poly.GetPointData()), ("cell", poly.GetCellData()),
                         ("field", poly.GetFieldData())):
        arrays = [attrs.GetAbstractArray(i) for i in range(attrs.GetNumberOfArrays())]
        for arr in sorted(arrays, key=lambda a: a.GetName() or ""):
            h.update(label.encode() + b" ")
            array_digest(h, arr)
            names.append("%s:%s" % (label, arr.GetName()))
    DIGESTED[path] = names
    return h.hexdigest(), poly.GetNumberOfPoints(), poly.GetNumberOfCells()


def run(exe, workdir, threads):
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    cmd = [os.path.abspath(exe)] + PIPELINE + ["--threads", str(threads)]
    done = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True)
    if done.returncode != 0:
        print("FAILED: %s exited with %d\n%s" % (" ".join(cmd), done.returncode, done.stderr))
        sys.exit(1)
    return {name: data_digest(os.path.join(workdir, "urbanmesh-output", name)) for name in OUTPUTS}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--expected", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--update", action="store_true", help="write the current digests")
    a = ap.parse_args()
    two = run(a.exe, os.path.join(a.workdir, "threads-2"), 2)
    if a.update:
        with open(a.expected, "w") as f:
            f.write("# md5 of the data of each output of `urbanmesh %s` (synthetic building);\n"
                    "# written by TestDeterministicPipeline.py --update, the same in both "
                    "flavours.\n" % " ".join(PIPELINE))
            for name in OUTPUTS:
                f.write("%s %s %d points %d cells\n" % ((name,) + two[name]))
        print("wrote", a.expected)
        return 0
    expected = {}
    with open(a.expected) as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                parts = line.split()
                expected[parts[0]] = parts[1]
    one = run(a.exe, os.path.join(a.workdir, "threads-1"), 1)
    bad = 0
    for name in OUTPUTS:
        digest, points, cells = two[name]
        print("%-28s %s  %7d points %7d cells" % (name, digest, points, cells))
        if digest != expected.get(name):
            print("FAILED: %s: md5 %s, expected %s (arrays hashed: %s)" % (
                name, digest, expected.get(name),
                ", ".join(DIGESTED[os.path.join(a.workdir, "threads-2", "urbanmesh-output", name)])))
            bad += 1
        if one[name][0] != digest:
            print("FAILED: %s differs between 1 and 2 threads (%s)" % (name, one[name][0]))
            bad += 1
    if bad:
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
