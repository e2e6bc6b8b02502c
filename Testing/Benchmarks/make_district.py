#!/usr/bin/python3
"""Builds a synthetic district from the shared City3D scans: copies of the building clouds placed
row by row (each copy rotated by a multiple of 90 degrees, shifted by a random offset and a gap
of a few metres) at UTM-size coordinates, until the point count asked for is reached (the last
copy is cut short). Written by streaming, one copy at a time: memory is one scan, never the
district. Output: binary little-endian PLY, double x y z, float nx ny nz.

  make_district.py OUT.ply POINTS [--origin 85000 445000] [--gap 6] [--seed 1]
                   [--scans DIR] [--row-width M] [--only SCAN.ply]

vaihingen_00000.ply (float32 UTM, quantised) is left out on purpose."""
import argparse
import math
import os
import sys

import numpy as np

SCANS = ["ahn3_02533.ply", "dales3d_00017.ply", "dales3d_00052.ply", "ahn3_00303.ply",
         "ahn3_00717.ply"]


def read_scan(path):
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline().decode("ascii").strip()
            header.append(line)
            if line == "end_header":
                break
        n = 0
        props = []
        for h in header:
            w = h.split()
            if w[:2] == ["element", "vertex"]:
                n = int(w[2])
            elif w[:1] == ["property"]:
                props.append((w[2], {"float": "<f4", "uchar": "u1", "double": "<f8"}[w[1]]))
        v = np.frombuffer(f.read(n * np.dtype(props).itemsize), dtype=np.dtype(props), count=n)
    xyz = np.stack([v["x"], v["y"], v["z"]], 1).astype(np.float64)
    nrm = np.stack([v["nx"], v["ny"], v["nz"]], 1).astype(np.float32)
    return xyz - xyz.min(axis=0) * np.array([1, 1, 0]), nrm


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("points", type=float, help="number of points (1e7 works)")
    ap.add_argument("--origin", nargs=2, type=float, default=[85000.0, 445000.0])
    ap.add_argument("--gap", type=float, default=6.0, help="metres between neighbouring copies")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--row-width", type=float, default=0, help="0: square district")
    ap.add_argument("--only", default="", help="use this one scan (file name) for every copy")
    ap.add_argument("--scans", default=os.path.join(os.path.dirname(__file__), "../../../shared/data/city3d"))
    a = ap.parse_args()
    total = int(a.points)
    rng = np.random.default_rng(a.seed)
    scans = [read_scan(os.path.join(a.scans, s)) for s in ([a.only] if a.only else SCANS)]
    mean_pts = np.mean([len(s[0]) for s in scans])
    mean_area = np.mean([(np.ptp(s[0][:, 0]) + a.gap) * (np.ptp(s[0][:, 1]) + a.gap) for s in scans])
    row_width = a.row_width or math.sqrt(total / mean_pts * mean_area)
    tmp = a.out + ".part"
    written = 0
    copies = 0
    with open(tmp, "wb") as f:
        f.write((f"ply\nformat binary_little_endian 1.0\ncomment UrbanMesh make_district.py "
                 f"seed {a.seed}\nelement vertex {total}\nproperty double x\nproperty double y\n"
                 f"property double z\nproperty float nx\nproperty float ny\nproperty float nz\n"
                 f"end_header\n").encode("ascii"))
        rec = np.dtype([("x", "<f8"), ("y", "<f8"), ("z", "<f8"), ("nx", "<f4"), ("ny", "<f4"), ("nz", "<f4")])
        x = y = row_h = 0.0
        k = 0
        while written < total:
            xyz, nrm = scans[k % len(scans)]
            k += 1
            turns = int(rng.integers(4))
            c, s = [(1, 0), (0, 1), (-1, 0), (0, -1)][turns]
            rot = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]], dtype=np.float64)
            p = xyz @ rot.T
            nn = (nrm.astype(np.float64) @ rot.T).astype(np.float32)
            p[:, :2] -= p[:, :2].min(axis=0)
            w, h = np.ptp(p[:, 0]), np.ptp(p[:, 1])
            if x > 0 and x + w > row_width:
                x, y, row_h = 0.0, y + row_h + a.gap, 0.0
            jitter = rng.uniform(0, a.gap / 2, size=2)
            p[:, 0] += a.origin[0] + x + jitter[0]
            p[:, 1] += a.origin[1] + y + jitter[1]
            x += w + a.gap
            row_h = max(row_h, h)
            m = min(len(p), total - written)
            out = np.empty(m, dtype=rec)
            out["x"], out["y"], out["z"] = p[:m, 0], p[:m, 1], p[:m, 2]
            out["nx"], out["ny"], out["nz"] = nn[:m, 0], nn[:m, 1], nn[:m, 2]
            f.write(out.tobytes())
            written += m
            copies += 1
    os.replace(tmp, a.out)
    print(f"wrote {a.out}: {written} points, {copies} building copies, rows {row_width:.0f} m wide, "
          f"{y + row_h:.0f} m deep, origin {a.origin[0]:.0f} {a.origin[1]:.0f}")


if __name__ == "__main__":
    sys.exit(main())
