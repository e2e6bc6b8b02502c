#!/usr/bin/env python3
"""Robustness suite of the `urbanmesh` command line: small valid PLY (ASCII and binary), OFF,
OBJ, XYZ and VTP files, the corpus of inputs that once failed (Testing/Data/Fuzz) and a fixed,
seeded budget of mutations of them, through info, convert, decimate, reconstruct, features and
compare.

A case passes when the tool either succeeds (exit 0, its output file there and not empty, and
readable again by `urbanmesh info` when checked) or fails cleanly: exit 1 or 2, stderr exactly one
`urbanmesh: error: ...` line, and no output or temporary file left. A crash (signal), a sanitizer
report, a case using more than --time-limit seconds of CPU (or five times that in wall time),
a half-written file or any other stderr on failure fails the case. Each failing input is kept under WORKDIR/failures/ with the command
that replays it.

  fuzz_cli.py --exe urbanmesh [--corpus DIR] [--cases N] [--seed S] [--only K]
              [--time-limit SEC] [--jobs J] [--workdir DIR]

Case K of seed S is the same whatever N and J."""
import argparse
import concurrent.futures
import math
import os
import random
import re
import resource
import shutil
import signal
import struct
import subprocess
import sys
import time

SANITIZER = re.compile(r"AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:|"
                       r"Segmentation fault|core dumped")
ERROR_LINE = re.compile(r"^urbanmesh: error: [^\n]+\n?$")
MESH_EXT = ("ply", "vtp", "off", "obj", "vtk")
CLOUD_EXT = ("ply", "xyz", "vtp")


# ------------------------------------------------------------------------------- valid seeds
def sphere(n):
    """A closed octahedral sphere: (points, triangles) with exact shared vertices."""
    corners = [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1)]
    faces = [(0, 2, 4), (2, 1, 4), (1, 3, 4), (3, 0, 4), (2, 0, 5), (1, 2, 5), (3, 1, 5), (0, 3, 5)]
    points, index, tris = [], {}, []

    def vertex(p):
        r = math.sqrt(sum(c * c for c in p))
        q = tuple(round(c / r, 12) for c in p)
        if q not in index:
            index[q] = len(points)
            points.append(q)
        return index[q]

    for a, b, c in faces:
        A, B, C = corners[a], corners[b], corners[c]

        def at(i, j):
            return vertex(tuple(A[k] + (B[k] - A[k]) * i / n + (C[k] - A[k]) * j / n
                                for k in range(3)))
        for j in range(n):
            for i in range(n - j):
                tris.append((at(i, j), at(i + 1, j), at(i, j + 1)))
                if i + j + 1 < n:
                    tris.append((at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)))
    return points, tris


def ply_ascii(points, tris, normals=None, extra=None):
    out = ["ply", "format ascii 1.0", "element vertex %d" % len(points),
           "property float x", "property float y", "property float z"]
    if normals:
        out += ["property float nx", "property float ny", "property float nz"]
    if extra:
        out += ["property uchar %s" % extra[0]]
    out += ["element face %d" % len(tris), "property list uchar int vertex_indices", "end_header"]
    for i, p in enumerate(points):
        row = ["%.6g" % c for c in p]
        if normals:
            row += ["%.6g" % c for c in normals[i]]
        if extra:
            row.append(str(extra[1][i]))
        out.append(" ".join(row))
    out += ["3 %d %d %d" % t for t in tris]
    return ("\n".join(out) + "\n").encode()


def ply_binary(points, tris, normals=None):
    head = ["ply", "format binary_little_endian 1.0", "element vertex %d" % len(points),
            "property float x", "property float y", "property float z"]
    if normals:
        head += ["property float nx", "property float ny", "property float nz"]
    head += ["element face %d" % len(tris), "property list uchar int vertex_indices", "end_header"]
    body = bytearray(("\n".join(head) + "\n").encode())
    for i, p in enumerate(points):
        body += struct.pack("<3f", *p)
        if normals:
            body += struct.pack("<3f", *normals[i])
    for t in tris:
        body += struct.pack("<B3i", 3, *t)
    return bytes(body)


def off(points, tris):
    out = ["OFF", "%d %d 0" % (len(points), len(tris))]
    out += ["%.6g %.6g %.6g" % p for p in points]
    out += ["3 %d %d %d" % t for t in tris]
    return ("\n".join(out) + "\n").encode()


def obj(points, tris):
    out = ["v %.6g %.6g %.6g" % p for p in points]
    out += ["f %d %d %d" % (t[0] + 1, t[1] + 1, t[2] + 1) for t in tris]
    return ("\n".join(out) + "\n").encode()


def xyz(points, normals):
    return ("".join("%.6g %.6g %.6g %.6g %.6g %.6g\n" % (p + n) for p, n in zip(points, normals))
            ).encode()


def vtp(points, tris, arrays):
    """ASCII VTK XML PolyData with uint8 point arrays (IsFeature, Locked, ...)."""
    pts = " ".join("%.6g %.6g %.6g" % p for p in points)
    conn = " ".join("%d %d %d" % t for t in tris)
    offs = " ".join(str(3 * (i + 1)) for i in range(len(tris)))
    data = "".join('<DataArray type="UInt8" Name="%s" format="ascii">%s</DataArray>'
                   % (name, " ".join(str(v) for v in values)) for name, values in arrays)
    return ('<?xml version="1.0"?>\n<VTKFile type="PolyData" version="0.1" byte_order="LittleEndian">'
            '<PolyData><Piece NumberOfPoints="%d" NumberOfPolys="%d"><PointData>%s</PointData>'
            '<Points><DataArray type="Float32" NumberOfComponents="3" format="ascii">%s</DataArray>'
            '</Points><Polys><DataArray type="Int64" Name="connectivity" format="ascii">%s</DataArray>'
            '<DataArray type="Int64" Name="offsets" format="ascii">%s</DataArray></Polys>'
            '</Piece></PolyData></VTKFile>\n'
            % (len(points), len(tris), data, pts, conn, offs)).encode()


def make_seeds():
    """name -> bytes; the meshes are closed spheres, the clouds their vertices with normals."""
    pts, tris = sphere(6)
    normals = [p for p in pts]  # unit sphere: the position is the outward normal
    feature = [1 if abs(p[2]) > 0.9 else 0 for p in pts]
    cloud_pts, _ = sphere(9)
    return {
        "mesh_ascii.ply": ply_ascii(pts, tris),
        "mesh_binary.ply": ply_binary(pts, tris),
        "mesh_locked.ply": ply_ascii(pts, tris, extra=("Locked", feature)),
        "mesh.off": off(pts, tris),
        "mesh.obj": obj(pts, tris),
        "mesh_features.vtp": vtp(pts, tris, [("IsFeature", feature), ("Locked", feature)]),
        "cloud.xyz": xyz(cloud_pts, cloud_pts),
        "cloud_binary.ply": ply_binary(cloud_pts, [], normals=cloud_pts),
        "cloud_ascii.ply": ply_ascii(cloud_pts, [], normals=cloud_pts),
    }


# --------------------------------------------------------------------------------- mutations
NUMBERS = [b"nan", b"-nan", b"inf", b"-inf", b"-1", b"0", b"1e308", b"-1e308", b"1e-320",
           b"4294967296", b"2147483647", b"2147483648", b"99999999999", b"1.5", b"", b"x"]
PLY_WORDS = [b"float", b"double", b"uchar", b"int", b"uint", b"char", b"short", b"list",
             b"binary_big_endian", b"binary_little_endian", b"ascii", b"vertex", b"face",
             b"end_header", b"property", b"element"]


VALUES = [b"nan", b"inf", b"-inf", b"1e30", b"-1e30", b"1e-30", b"0", b"5419358.5", b"1e7"]


def mutate_values(data, rng):
    """Keeps the file well-formed but changes a few coordinates (NaN, Inf, huge, tiny, UTM-sized,
    coincident), so that most of these cases reach the filters instead of the readers' checks."""
    data = bytearray(data)
    end = data.find(b"end_header\n")
    if end >= 0 and b"binary" in data[:end]:
        body = end + len(b"end_header\n")
        for _ in range(rng.randint(1, 5)):
            at = body + 4 * rng.randrange(max(1, (len(data) - body) // 4 - 1))
            data[at:at + 4] = struct.pack("<f", float(rng.choice(VALUES)))
        return bytes(data)
    numbers = list(re.finditer(rb"-?[0-9]+\.[0-9]*(e-?[0-9]+)?", bytes(data)))
    for m in sorted(rng.sample(numbers, min(len(numbers), rng.randint(1, 5))),
                    key=lambda m: -m.start()):
        data[m.start():m.end()] = rng.choice(VALUES)
    return bytes(data)


def mutate(data, rng):
    if rng.random() < 0.4:
        return mutate_values(data, rng)
    data = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        kind = rng.randrange(10)
        n = len(data)
        if kind == 0 and n:  # flip bytes
            for _ in range(rng.randint(1, 8)):
                data[rng.randrange(n)] = rng.randrange(256)
        elif kind == 1:  # truncate
            del data[rng.randint(0, n):]
        elif kind == 2:  # insert random bytes
            at = rng.randint(0, n)
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
        elif kind == 3 and n:  # delete a chunk
            at = rng.randrange(n)
            del data[at:at + rng.randint(1, 64)]
        elif kind == 4 and n:  # duplicate a chunk
            at = rng.randrange(n)
            chunk = data[at:at + rng.randint(1, 256)]
            to = rng.randint(0, n)
            data[to:to] = chunk
        elif kind in (5, 6):  # replace a number (coordinates, indices, header counts)
            numbers = [m for m in re.finditer(rb"-?[0-9]+(\.[0-9]*)?(e-?[0-9]+)?", bytes(data))]
            if numbers:
                # Header numbers (element counts, OFF counts) are the first few: favour them.
                m = numbers[rng.randrange(min(len(numbers), 6))] if rng.random() < 0.5 \
                    else numbers[rng.randrange(len(numbers))]
                data[m.start():m.end()] = rng.choice(NUMBERS)
        elif kind == 7:  # replace a PLY keyword
            words = [m for m in re.finditer(rb"[a-z_]+", bytes(data[:4096]))]
            if words:
                m = rng.choice(words)
                data[m.start():m.end()] = rng.choice(PLY_WORDS)
        elif kind == 8:  # delete, duplicate or swap whole lines
            lines = bytes(data).split(b"\n")
            if len(lines) > 1:
                i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
                op = rng.randrange(3)
                if op == 0:
                    del lines[i]
                elif op == 1:
                    lines.insert(j, lines[i])
                else:
                    lines[i], lines[j] = lines[j], lines[i]
                data = bytearray(b"\n".join(lines))
        else:  # empty or whitespace only
            data = bytearray(rng.choice([b"", b"\n", b" \n\n", b"ply\n"]))
    return bytes(data)


# ------------------------------------------------------------------------------------- cases
def command_for(name, rng):
    """A random command for an input file name (its extension decides what makes sense)."""
    ext = name.rsplit(".", 1)[-1]
    common = ["-q", "--threads", str(rng.choice([1, 1, 2]))]
    choice = rng.randrange(6)
    if choice == 0:
        return ["info", name], None
    if choice == 1:
        out = "out." + rng.choice(MESH_EXT + ("xyz",))
        return ["convert", name, "-o", out] + common, out
    if choice == 2 and ext != "xyz":
        out = "out." + rng.choice(MESH_EXT)
        args = ["decimate", name, "-o", out, "--faces", str(rng.choice([0, 1, 10, 50, 150, 400]))]
        args += rng.choice([[], ["--penalty", "none"], ["--penalty", "lock"],
                            ["--locked-array", "Locked"], ["--max-valence", "3"],
                            ["--allow-non-manifold", "--no-preserve-topology"],
                            ["--min-quality", "0", "--max-normal-deviation", "0"]])
        return args + common, out
    if choice == 3:
        out = "out." + rng.choice(("ply", "vtp"))
        args = ["reconstruct", name, "-o", out, "--depth", str(rng.randint(1, 5))]
        args += rng.choice([[], ["--ignore-normals"], ["--no-repair-normals"], ["--trim", "0.1"],
                            ["--orientation", "propagate"], ["--neighbours", "3"]])
        return args + common, out
    if choice == 4:
        out = "out.vtp"
        args = ["features", name, "-o", out]
        args += rng.choice([[], ["--scales", "1"], ["--mode", "absolute"], ["--spacing", "0.5"]])
        return args + common, out
    out = rng.choice([None, "dist.vtp"])
    args = ["compare", name, "reference.ply"] + (["-o", out] if out else [])
    args += rng.choice([[], ["--face-samples", "100"], ["--direction", "ref"]])
    return args + common, out


def run_case(exe, workdir, case_id, name, data, args, out, limit, reference, check_output):
    """Runs one command in a fresh directory; returns (verdict, detail)."""
    d = os.path.join(workdir, "case-%s" % case_id)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)
    with open(os.path.join(d, "reference.ply"), "wb") as f:
        f.write(reference)
    before = set(os.listdir(d))
    start = time.time()
    # CPU time is the limit (the verdict must not depend on the load of a shared machine);
    # wall time, five times longer, catches what hangs without using the CPU.
    def cpu_limit():
        resource.setrlimit(resource.RLIMIT_CPU, (limit, limit + 5))

    proc = subprocess.Popen([exe] + args, cwd=d, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            start_new_session=True, preexec_fn=cpu_limit)
    try:
        _, err = proc.communicate(timeout=5 * limit)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.communicate()
        return "fail", "no result within %d s of wall time (a hang?)" % (5 * limit), d
    if proc.returncode == -signal.SIGXCPU:
        return "fail", "more than %d s of CPU time (a quadratic path?)" % limit, d
    seconds = time.time() - start
    err = err.decode(errors="replace")
    rc = proc.returncode
    left = sorted(set(os.listdir(d)) - before - ({out} if out else set()))
    if rc < 0:
        return "fail", "killed by signal %d\n%s" % (-rc, err[-3000:]), d
    if SANITIZER.search(err):
        return "fail", "sanitizer report (exit %d)\n%s" % (rc, err[-6000:]), d
    if left:
        return "fail", "files left behind: %s (exit %d)\n%s" % (left, rc, err[-2000:]), d
    if rc == 0:
        if "urbanmesh: error:" in err:
            return "fail", "exit 0 but an error was printed\n" + err[-2000:], d
        if out:
            path = os.path.join(d, out)
            if not os.path.isfile(path) or os.path.getsize(path) == 0:
                return "fail", "exit 0 but the output %s is missing or empty" % out, d
            if check_output:
                back = subprocess.run([exe, "info", out], cwd=d, capture_output=True,
                                      timeout=limit)
                if back.returncode != 0:
                    return "fail", "the output %s cannot be read back: %s" % (
                        out, back.stderr.decode(errors="replace")[-1000:]), d
        shutil.rmtree(d, ignore_errors=True)
        return "ok", "%.2f s" % seconds, d
    if rc not in (1, 2):
        return "fail", "exit %d (expected 0, 1 or 2)\n%s" % (rc, err[-2000:]), d
    if out and os.path.exists(os.path.join(d, out)):
        return "fail", "exit %d but the output %s was written" % (rc, out), d
    if not ERROR_LINE.match(err):
        return "fail", "exit %d but stderr is not one 'urbanmesh: error:' line:\n%s" % (
            rc, err[-2000:]), d
    shutil.rmtree(d, ignore_errors=True)
    return "error", err.strip(), d


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", required=True)
    ap.add_argument("--corpus")
    ap.add_argument("--cases", type=int, default=200)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--only", type=int)
    ap.add_argument("--time-limit", type=int, default=30)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--workdir", default="fuzz-cli-work")
    a = ap.parse_args()
    exe = os.path.abspath(a.exe)
    workdir = os.path.abspath(a.workdir)
    shutil.rmtree(workdir, ignore_errors=True)
    os.makedirs(workdir)
    seeds = make_seeds()
    reference = seeds["mesh_binary.ply"]
    corpus, extra_commands = {}, {}
    if a.corpus and os.path.isdir(a.corpus):
        for fn in sorted(os.listdir(a.corpus)):
            if fn.rsplit(".", 1)[-1] in ("ply", "off", "obj", "xyz", "vtp", "vtk", "txt", "pts", "las", "laz"):
                with open(os.path.join(a.corpus, fn), "rb") as f:
                    corpus[fn] = f.read()
                # NAME.cmd: the commands that once failed on it, one a line, {in} for the file.
                if os.path.isfile(os.path.join(a.corpus, fn + ".cmd")):
                    with open(os.path.join(a.corpus, fn + ".cmd")) as f:
                        extra_commands[fn] = [line.replace("{in}", fn).split()
                                              for line in f if line.strip()]

    jobs = []  # (id, name, data, args, out, must_succeed, check_output)
    if a.only is None:
        # The valid seeds must work (else the harness tests nothing but errors), every corpus file
        # as it is with every command.
        for name, data in seeds.items():
            cloud = name.startswith("cloud")
            cmd = ["reconstruct", name, "-o", "out.ply", "--depth", "4", "-q", "--threads", "1"] \
                if cloud else ["decimate", name, "-o", "out.ply", "--faces", "50", "-q",
                               "--threads", "1"]
            jobs.append(("seed-" + name, name, data, cmd, "out.ply", True, True))
            jobs.append(("seed-info-" + name, name, data, ["info", name], None, True, False))
        for name, data in corpus.items():
            for k, cmd in enumerate([["info", name],
                                     ["convert", name, "-o", "out.vtp", "-q"],
                                     ["decimate", name, "-o", "out.ply", "--faces", "20", "-q",
                                      "--threads", "2"],
                                     ["reconstruct", name, "-o", "out.ply", "--depth", "4", "-q",
                                      "--threads", "2"],
                                     ["features", name, "-o", "out.vtp", "-q"],
                                     ["compare", name, "reference.ply", "-q"]]
                                    + extra_commands.get(name, [])):
                out = cmd[cmd.index("-o") + 1] if "-o" in cmd else None
                jobs.append(("corpus-%s-%d" % (name, k), name, data, cmd, out, False, True))
    pool = list(seeds.items()) + list(corpus.items())
    for k in ([a.only] if a.only is not None else range(a.cases)):
        rng = random.Random(a.seed * 1000003 + k)
        name, data = rng.choice(pool)
        data = mutate(data, rng)
        args, out = command_for(name, rng)
        jobs.append(("%d" % k, name, data, args, out, False, rng.random() < 0.25))

    start = time.time()
    counts = {"ok": 0, "error": 0, "fail": 0}
    by_command = {}
    failures = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as ex:
        futures = {ex.submit(run_case, exe, workdir, j[0], j[1], j[2], j[3], j[4], a.time_limit,
                             reference, j[6]): j for j in jobs}
        for fut in concurrent.futures.as_completed(futures):
            j = futures[fut]
            verdict, detail, d = fut.result()
            if j[5] and verdict != "ok":
                verdict, detail = "fail", "a valid seed must succeed: " + detail
            counts[verdict] += 1
            c = by_command.setdefault(j[3][0], {"ok": 0, "error": 0, "fail": 0})
            c[verdict] += 1
            if verdict == "fail":
                keep = os.path.join(workdir, "failures", "case-%s" % j[0])
                os.makedirs(os.path.dirname(keep), exist_ok=True)
                if os.path.isdir(d):
                    shutil.move(d, keep)
                replay = ("--seed %d --only %s" % (a.seed, j[0])) if j[0][0].isdigit() else j[0]
                failures.append("FAILED case %s: urbanmesh %s\n  input kept in %s (replay: %s)\n  %s"
                                % (j[0], " ".join(j[3]), keep, replay,
                                   detail.replace("\n", "\n  ")))
    for f in sorted(failures):
        print(f)
    seconds = time.time() - start
    print("fuzz_cli: %d cases in %.1f s (seed %d): %d ok, %d clean errors, %d failed"
          % (len(jobs), seconds, a.seed, counts["ok"], counts["error"], counts["fail"]))
    for cmd in sorted(by_command):
        c = by_command[cmd]
        print("  %-12s %4d ok %4d clean errors %4d failed" % (cmd, c["ok"], c["error"], c["fail"]))
    return 1 if counts["fail"] else 0


if __name__ == "__main__":
    sys.exit(main())
