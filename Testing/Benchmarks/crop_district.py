#!/usr/bin/python3
"""Crop a district's points (binary little-endian PLY, double x y z [float nx ny nz]) to a block
of tiles of a given tiling, with their margins, so that a small run reproduces those tiles of the
whole run bit for bit: the points keep their order, and two anchor points at the tiling's origin
carry the scene's z range (the shared Poisson lattice is centred on it) and pin the origin (the
tiling starts at floor(min x), floor(min y)). The anchors' tile has two points and is skipped.

  crop_district.py IN.ply OUT.ply --origin X Y --size S --margin M --tiles I0 I1 J0 J1

keeps the points within the cores + margins of tiles I0..I1 x J0..J1 (inclusive). The margin
band of the block is kept too, so the block's own tiles see every point they saw in the whole
run; the tiles around it run on part of their points (their outer seams differ)."""
import argparse

import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("input")
    ap.add_argument("output")
    ap.add_argument("--origin", nargs=2, type=float, required=True)
    ap.add_argument("--size", type=float, required=True)
    ap.add_argument("--margin", type=float, required=True)
    ap.add_argument("--tiles", nargs=4, type=int, required=True, metavar=("I0", "I1", "J0", "J1"))
    a = ap.parse_args()
    with open(a.input, "rb") as f:
        header = b""
        while not header.endswith(b"end_header\n"):
            line = f.readline()
            if not line:
                raise SystemExit(f"{a.input}: truncated header")
            header += line
        offset = f.tell()
    lines = header.decode("ascii").splitlines()
    if "format binary_little_endian 1.0" not in lines:
        raise SystemExit(f"{a.input}: only binary_little_endian PLY")
    tmap = {"float": "<f4", "double": "<f8"}
    props, n = [], 0
    for h in lines:
        w = h.split()
        if w[:2] == ["element", "vertex"]:
            n = int(w[2])
        elif w[:1] == ["property"]:
            props.append((w[2], tmap[w[1]]))
    dt = np.dtype(props)
    v = np.memmap(a.input, dtype=dt, mode="r", offset=offset, shape=(n,))
    i0, i1, j0, j1 = a.tiles
    ox, oy = a.origin
    x0, x1 = ox + i0 * a.size - a.margin, ox + (i1 + 1) * a.size + a.margin
    y0, y1 = oy + j0 * a.size - a.margin, oy + (j1 + 1) * a.size + a.margin
    zmin, zmax = float(v["z"].min()), float(v["z"].max())
    keep = (v["x"] >= x0) & (v["x"] <= x1) & (v["y"] >= y0) & (v["y"] <= y1)
    out = np.zeros(int(keep.sum()) + 2, dtype=dt)
    out[2:] = v[keep]
    for k, z in enumerate((zmin, zmax)):
        out[k]["x"], out[k]["y"], out[k]["z"] = ox, oy, z
        if "nz" in dt.names:
            out[k]["nz"] = 1
    with open(a.output, "wb") as f:
        f.write(header.replace(f"element vertex {n}\n".encode(),
                               f"element vertex {len(out)}\n".encode()))
        f.write(out.tobytes())
    print(f"{len(out) - 2} points of {n} in x [{x0}, {x1}] y [{y0}, {y1}], "
          f"2 anchors at ({ox}, {oy}) z {zmin} and {zmax}")


if __name__ == "__main__":
    main()
