#!/usr/bin/env python3
"""glb with Draco against the binary PLY of the same level and against Google's draco_encoder
(peer: Debian's `draco` package) on the same PLY at the same position bits, for the levels of
`urbanmesh export`. Goal (issue 18): glb <= 1/8 of the PLY, positions decoded within 1 mm at
national-grid (RD) coordinates. Not a test.

    python3 Testing/Benchmarks/bench_gltf.py --exe <build>/bin/urbanmesh [--mesh M] [--work DIR]

The mesh is recentred (City3D); --shift puts it back at RD-size coordinates (85000, 446000), so
float32 without the offset would lose centimetres. Prints one markdown table per setting."""
import argparse
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--exe", required=True)
parser.add_argument("--mesh", default="/work/shared/data/meshes/ahn3_02533_poisson_d11.ply")
parser.add_argument("--work", default="/tmp/urbanmesh-bench-gltf")
parser.add_argument("--lod", default="0.1,0.03,0.01")
parser.add_argument("--threads", default="2")
args = parser.parse_args()
encoder = shutil.which("draco_encoder")


def ply_range(path):
    """Largest extent of a binary little-endian PLY with float x y z first (what export --ply writes)."""
    with open(path, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            header += f.readline()
        n = int(re.search(rb"element vertex (\d+)", header).group(1))
        props = re.findall(rb"property (\w+) (\w+)\n", header.split(b"element face")[0])
        size = {b"float": 4, b"double": 8, b"uchar": 1, b"int": 4}
        stride = sum(size[p[0]] for p in props)
        fmt = "<ddd" if props[0][0] == b"double" else "<fff"
        data = f.read(n * stride)
    lo = [math.inf] * 3
    hi = [-math.inf] * 3
    for i in range(n):
        p = struct.unpack_from(fmt, data, i * stride)
        for k in range(3):
            lo[k] = min(lo[k], p[k])
            hi[k] = max(hi[k], p[k])
    return max(hi[k] - lo[k] for k in range(3))


settings = [("0.001", "3", "off", "defaults (tolerance 1 mm, speed 3, no normals: the input has none)"),
            ("0.001", "3", "on", "tolerance 1 mm, speed 3, --normals on (computed on each level)"),
            ("0.0005", "3", "off", "tolerance 0.5 mm (the former default), speed 3")]
print("mesh: %s (%d bytes)\n" % (args.mesh, os.path.getsize(args.mesh)))
for tolerance, speed, normals, label in settings:
    out = os.path.join(args.work, "tol%s_speed%s_normals%s" % (tolerance, speed, normals))
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(args.work, exist_ok=True)
    cmd = [args.exe, "export", args.mesh, out, "--lod", args.lod, "--draco", "--tolerance", tolerance,
           "--draco-speed", speed, "--normals", normals, "--shift", "85000,446000,0", "--epsg", "28992", "--ply", "--verify",
           "--threads", args.threads, "-q"]
    start = time.time()
    run = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.time() - start
    if run.returncode != 0:
        print("export failed:", run.stderr)
        sys.exit(1)
    print("### %s\n\n`%s` (%.1f s)\n" % (label, " ".join(cmd), seconds))
    print("| level | keep | faces | Hausdorff [m] | PLY [bytes] | glb [bytes] | PLY/glb | goal >= 8 | decoded max [m] | draco_encoder .drc [bytes] | glb/drc |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for line in run.stdout.splitlines():
        m = re.match(r"(lod\d+)\s+([\d.e-]+)\s+([\d,]+)\s+([\d.e+-]+)\s+(\d+)\s+(\d+)\s+([\d.]+)\s+([\d.e+-]+)", line)
        if not m:
            continue
        name, keep, faces, error, glb, ply, _, decoded = m.groups()
        glb, ply = int(glb), int(ply)
        drc, ratio = "-", "-"
        if encoder:
            bits = max(8, min(30, math.ceil(math.log2(ply_range(os.path.join(out, name + ".ply")) * math.sqrt(3) / (2 * float(tolerance)) + 1))))
            target = os.path.join(out, name + ".drc")
            subprocess.run([encoder, "-i", os.path.join(out, name + ".ply"), "-o", target, "-qp", str(bits), "-cl", "10"],
                           capture_output=True, check=True)
            drc = os.path.getsize(target)
            ratio = "%.3f" % (glb / drc)
            drc = "%d (qp %d)" % (drc, bits)
        print("| %s | %s | %s | %s | %d | %d | %.2f | %s | %s | %s | %s |" % (
            name, keep, faces, error, ply, glb, ply / glb, "yes" if ply / glb >= 8 else "no", decoded, drc, ratio))
    print()
