#!/usr/bin/env python3
"""glb with Draco against the binary PLY of the same level and against Google's draco_encoder
(peer: Debian's `draco` package) on the same PLY at the same position bits, for the levels of
`urbanmesh export`. Goal (issue 18): glb <= 1/8 of the PLY, positions decoded within 1 mm at
national-grid (RD) coordinates. Not a test.

    python3 Testing/Benchmarks/bench_gltf.py --exe <build>/bin/urbanmesh [--mesh M] [--work DIR]

The mesh is recentred (City3D); --shift puts it back at RD-size coordinates (85000, 446000), so
float32 without the offset would lose centimetres. Prints one markdown table per setting, then
where the bytes of each level go (glb container, JSON, Draco connectivity and positions; the PLY's
header, vertices and faces, and the size of the same PLY with double coordinates at RD), then the
coarsest level at several position tolerances. "decoded max" is the symmetric nearest-vertex
distance between the decoded glb and the level, also taken per coordinate: Draco's cubic grid
bounds a coordinate by half its step, the distance by sqrt(3) times that."""
import argparse
import json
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


ROW = re.compile(r"(lod\d+)\s+([\d.e-]+)\s+([\d,]+)\s+([\d.e+-]+)\s+(\d+)\s+(\d+)\s+([\d.]+)\s+([\d.e+-]+)\s+([\d.e+-]+)")


def export(mesh, out, extra):
    """Runs urbanmesh export with --ply --verify; returns (command, seconds, rows by level name)."""
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.dirname(out), exist_ok=True)
    cmd = [args.exe, "export", mesh, out, "--draco", "--shift", "85000,446000,0", "--ply", "--verify",
           "--threads", args.threads, "-q"] + extra
    start = time.time()
    run = subprocess.run(cmd, capture_output=True, text=True)
    seconds = time.time() - start
    if run.returncode != 0:
        print("export failed:", " ".join(cmd), run.stderr)
        sys.exit(1)
    rows = {}
    for line in run.stdout.splitlines():
        m = ROW.match(line)
        if m:
            name, keep, faces, error, glb, ply, _, decoded, axis = m.groups()
            rows[name] = dict(keep=keep, faces=faces, error=error, glb=int(glb), ply=int(ply), decoded=float(decoded),
                              axis=float(axis))
    return cmd, seconds, rows


def glb_parts(path):
    """Bytes of a Draco glb: container (file and chunk headers), JSON chunk, Draco buffer, padding."""
    with open(path, "rb") as f:
        data = f.read()
    json_len = struct.unpack_from("<I", data, 12)[0]
    gltf = json.loads(data[20:20 + json_len])
    bin_len = struct.unpack_from("<I", data, 20 + json_len)[0]
    draco = sum(v["byteLength"] for v in gltf["bufferViews"])
    attributes = sorted(gltf["meshes"][0]["primitives"][0]["attributes"])
    return dict(total=len(data), container=28, json=json_len, draco=draco, pad=bin_len - draco, attributes=attributes)


def read_ply(path):
    """Header bytes, vertex property names and types, vertex and face records of a binary PLY."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.index(b"end_header\n") + len(b"end_header\n")
    header = data[:end].decode()
    nv = int(re.search(r"element vertex (\d+)", header).group(1))
    nf = int(re.search(r"element face (\d+)", header).group(1))
    props = re.findall(r"property (\w+) (\w+)\n", header.split("element face")[0])
    size = {"float": 4, "double": 8, "uchar": 1, "int": 4}
    stride = sum(size[t] for t, _ in props)
    return dict(header=end, props=props, nv=nv, nf=nf, stride=stride, vertices=data[end:end + nv * stride],
                faces=data[end + nv * stride:])


def topology(p):
    """Pieces, boundary edges and Euler characteristic V - E + F of a PLY's triangles: each handle
    and each boundary loop costs Edgebreaker extra symbols."""
    faces = [struct.unpack_from("<iii", p["faces"], 13 * f + 1) for f in range(p["nf"])]
    edges = {}
    parent = list(range(p["nv"]))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    for t in faces:
        for k in range(3):
            a, b = sorted((t[k], t[(k + 1) % 3]))
            edges[(a, b)] = edges.get((a, b), 0) + 1
            parent[find(a)] = find(b)
    used = {v for t in faces for v in t}
    pieces = len({find(v) for v in used})
    return pieces, sum(1 for c in edges.values() if c == 1), len(used) - len(edges) + len(faces)


def write_zero_ply(src, dst):
    """The same faces with every position at 0: Draco then spends its bytes on the connectivity only."""
    p = read_ply(src)
    with open(src, "rb") as f:
        head = f.read(p["header"])
    with open(dst, "wb") as f:
        f.write(head + bytes(len(p["vertices"])) + p["faces"])


def write_double_ply(src, dst, shift):
    """The level at its real (RD) coordinates in double: what a PLY needs to hold them to 1 mm
    (float32 at 446,000 m has a 31 mm step). Float PLY with x y z first only."""
    p = read_ply(src)
    assert [n for _, n in p["props"][:3]] == ["x", "y", "z"] and p["props"][0][0] == "float"
    rest = p["stride"] - 12
    head = "ply\nformat binary_little_endian 1.0\nelement vertex %d\n" % p["nv"]
    head += "".join("property double %s\n" % n for n in "xyz")
    head += "".join("property %s %s\n" % tn for tn in p["props"][3:])
    head += "element face %d\nproperty list uchar int vertex_indices\nend_header\n" % p["nf"]
    out = bytearray(head.encode())
    for i in range(p["nv"]):
        rec = p["vertices"][i * p["stride"]:(i + 1) * p["stride"]]
        x, y, z = struct.unpack_from("<fff", rec)
        out += struct.pack("<ddd", x + shift[0], y + shift[1], z + shift[2]) + rec[12:12 + rest]
    out += p["faces"]
    with open(dst, "wb") as f:
        f.write(out)


def peer(out, name, tolerance):
    """Google's draco_encoder on the level's PLY at the position bits our step rounds up to."""
    if not encoder:
        return "-", "-", None
    bits = max(8, min(30, math.ceil(math.log2(ply_range(os.path.join(out, name + ".ply")) * math.sqrt(3) / (2 * float(tolerance)) + 1))))
    target = os.path.join(out, name + ".drc")
    subprocess.run([encoder, "-i", os.path.join(out, name + ".ply"), "-o", target, "-qp", str(bits), "-cl", "10"],
                   capture_output=True, check=True)
    return os.path.getsize(target), bits, target


settings = [("0.001", "3", "off", "defaults (tolerance 1 mm as a distance, speed 3, no normals: the input has none)"),
            ("0.001", "3", "on", "tolerance 1 mm, speed 3, --normals on (computed on each level; the PLY carries them too)"),
            ("0.0005", "3", "off", "tolerance 0.5 mm (the former default), speed 3")]
print("mesh: %s (%d bytes)\n" % (args.mesh, os.path.getsize(args.mesh)))
defaults_out = None
for tolerance, speed, normals, label in settings:
    out = os.path.join(args.work, "tol%s_speed%s_normals%s" % (tolerance, speed, normals))
    defaults_out = defaults_out or out
    cmd, seconds, rows = export(args.mesh, out, ["--lod", args.lod, "--tolerance", tolerance, "--draco-speed", speed,
                                                 "--normals", normals, "--epsg", "28992"])
    print("### %s\n\n`%s` (%.1f s)\n" % (label, " ".join(cmd), seconds))
    print("| level | keep | faces | Hausdorff [m] | PLY [bytes] | glb [bytes] | PLY/glb | goal >= 8 | decoded max: distance [m] | decoded max: one coordinate [m] | draco_encoder .drc [bytes] | glb/drc |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for name, r in sorted(rows.items()):
        drc, bits, _ = peer(out, name, tolerance)
        ratio = "-" if drc == "-" else "%.3f" % (r["glb"] / drc)
        drc = drc if drc == "-" else "%d (qp %d)" % (drc, bits)
        print("| %s | %s | %s | %s | %d | %d | %.2f | %s | %.3e | %.3e | %s | %s |" % (
            name, r["keep"], r["faces"], r["error"], r["ply"], r["glb"], r["ply"] / r["glb"],
            "yes" if r["ply"] / r["glb"] >= 8 else "no", r["decoded"], r["axis"], drc, ratio))
    print()

# Where the bytes go, per level of the defaults run. Connectivity: our writer on the same faces
# with every position at 0 (Draco's position residuals are then all zero). Levels of at most
# 50,000 faces only: the export's error stage is quadratic on a mesh collapsed to one point.
print("### Where the bytes go (defaults run, levels of at most 50,000 faces)\n")
print("| level | glb | container | JSON | Draco | padding | Draco connectivity (positions 0) | Draco positions (rest) | attributes "
      "| PLY | PLY header | PLY vertices | PLY faces | PLY vertex properties | PLY, double x y z at RD [bytes] | double PLY/glb "
      "| pieces | boundary edges | V - E + F |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for name in sorted(n[:-4] for n in os.listdir(defaults_out) if re.match(r"lod\d+\.glb$", n)):
    g = glb_parts(os.path.join(defaults_out, name + ".glb"))
    ply_path = os.path.join(defaults_out, name + ".ply")
    p = read_ply(ply_path)
    if p["nf"] > 50000:
        continue
    zero = os.path.join(args.work, "zero", name + ".ply")
    os.makedirs(os.path.dirname(zero), exist_ok=True)
    write_zero_ply(ply_path, zero)
    export(zero, os.path.join(args.work, "zero", name), ["--lod", "1", "--normals", "off"])
    connectivity = glb_parts(os.path.join(args.work, "zero", name, "lod0.glb"))["draco"]
    double = os.path.join(args.work, "zero", name + "_rd_double.ply")
    write_double_ply(ply_path, double, (85000, 446000, 0))
    db = os.path.getsize(double)
    print("| %s | %d | %d | %d (%.1f%%) | %d | %d | %d (%.1f%%) | %d (%.1f%%) | %s | %d | %d | %d | %d | %s | %d | %.2f | %d | %d | %d |" % ((
        name, g["total"], g["container"], g["json"], 100.0 * g["json"] / g["total"], g["draco"], g["pad"],
        connectivity, 100.0 * connectivity / g["total"], g["draco"] - connectivity,
        100.0 * (g["draco"] - connectivity) / g["total"], " ".join(g["attributes"]), p["header"] + len(p["vertices"]) + len(p["faces"]),
        p["header"], len(p["vertices"]), len(p["faces"]), " ".join("%s %s" % tn for tn in p["props"]), db, db / g["total"])
        + topology(p)))
print()

# The position step against the size goal on the coarsest level (its PLY read back, --lod 1).
coarsest = os.path.join(defaults_out, "lod0.ply")
print("### Position tolerance on lod0 (its PLY exported again with --lod 1)\n")
print("| --tolerance [m] | Draco step [mm] | glb [bytes] | PLY/glb | decoded max: distance [m] | decoded max: one coordinate [m] |")
print("|---|---|---|---|---|---|")
for tolerance in ["0.001", "0.001155", "0.001732", "0.002", "0.0025", "0.003"]:
    cmd, _, rows = export(coarsest, os.path.join(args.work, "sweep", tolerance), ["--lod", "1", "--normals", "off",
                                                                               "--tolerance", tolerance])
    r = rows["lod0"]
    print("| %s | %.3f | %d | %.2f | %.3e | %.3e |" % (tolerance, 2000 * float(tolerance) / math.sqrt(3), r["glb"],
                                                  r["ply"] / r["glb"], r["decoded"], r["axis"]))
print("\n(`%s`, tolerance varied)" % " ".join(cmd))
