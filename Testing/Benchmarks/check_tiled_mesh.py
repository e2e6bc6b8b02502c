#!/usr/bin/python3
"""Independent check of a merged tiled mesh (binary little-endian PLY, float or double x y z,
uchar/int face lists of triangles): boundary edges along the tile seams, non-manifold edges,
duplicate vertices, face count. The seams are the interior planes of the tiling given on the
command line (as printed by the pipeline: origin, size, nx, ny).

  check_tiled_mesh.py mesh.ply --origin X Y --size S --nx NX --ny NY [--tol T]
                      [--expect-faces N --budget-tol 0.01] [--max-seam-boundary 0] [--list]

--list prints every non-manifold edge: its endpoints, the faces sharing it, the tile whose core
holds its midpoint, the seam window (the square around the nearest tile corner) it falls in and
its distance to the nearest interior seam plane in x and y.

Exit 1 when a --max-* or --expect-* condition fails (so tests can use it)."""
import argparse
import sys

import numpy as np


def read_ply(path):
    with open(path, "rb") as f:
        header = []
        while True:
            line = f.readline()
            if not line:
                raise SystemExit(f"{path}: truncated header")
            line = line.decode("ascii", "replace").strip()
            header.append(line)
            if line == "end_header":
                break
        if "format binary_little_endian 1.0" not in header:
            raise SystemExit(f"{path}: only binary_little_endian PLY is checked")
        nv = nf = 0
        vprops = []
        fprop = None
        elem = None
        for h in header:
            w = h.split()
            if w[:1] == ["element"]:
                elem = w[1]
                if elem == "vertex":
                    nv = int(w[2])
                elif elem == "face":
                    nf = int(w[2])
            elif w[:1] == ["property"] and elem == "vertex":
                vprops.append((w[2], w[1]))
            elif w[:1] == ["property"] and elem == "face":
                fprop = (w[2], w[3])
        tmap = {"float": "<f4", "float32": "<f4", "double": "<f8", "float64": "<f8",
                "uchar": "u1", "uint8": "u1", "char": "i1", "int": "<i4", "int32": "<i4",
                "uint": "<u4", "short": "<i2", "ushort": "<u2"}
        vdt = np.dtype([(n, tmap[t]) for n, t in vprops])
        v = np.frombuffer(f.read(nv * vdt.itemsize), dtype=vdt, count=nv)
        pts = np.stack([v["x"].astype(np.float64), v["y"].astype(np.float64),
                        v["z"].astype(np.float64)], axis=1)
        cnt_t, idx_t = tmap[fprop[0]], tmap[fprop[1]]
        fdt = np.dtype([("n", cnt_t), ("i", idx_t, (3,))])
        fa = np.frombuffer(f.read(nf * fdt.itemsize), dtype=fdt, count=nf)
        if nf and not np.all(fa["n"] == 3):
            raise SystemExit(f"{path}: only triangle faces are checked")
        return pts, fa["i"].astype(np.int64)


def list_non_manifold(a, pts, tri, key, edges, counts):
    nf = len(tri)
    for k, c in zip(edges, counts):
        i0, i1 = int(k // (len(pts) + 1)), int(k % (len(pts) + 1))
        faces = np.nonzero(key == k)[0] % nf
        mid = 0.5 * (pts[i0] + pts[i1])
        u = (mid[:2] - np.array(a.origin)) / a.size
        tile = np.floor(u).astype(int)
        window = np.rint(u).astype(int)
        dx, dy = [(u[d] - np.rint(u[d])) * a.size for d in range(2)]
        print(f"non-manifold edge {i0}-{i1}: {c} faces {sorted(faces.tolist())}; "
              f"({pts[i0][0]:.4f} {pts[i0][1]:.4f} {pts[i0][2]:.4f}) - "
              f"({pts[i1][0]:.4f} {pts[i1][1]:.4f} {pts[i1][2]:.4f}); "
              f"tile ({tile[0]},{tile[1]}), window ({window[0]},{window[1]}), "
              f"to the nearest seam plane dx {dx:+.4f} dy {dy:+.4f}")
        for f in sorted(faces.tolist()):
            print("    face %d: %s" % (f, " ".join("(%.4f %.4f %.4f)" % tuple(pts[v]) for v in tri[f])))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mesh")
    ap.add_argument("--origin", nargs=2, type=float, required=True)
    ap.add_argument("--size", type=float, required=True)
    ap.add_argument("--nx", type=int, required=True)
    ap.add_argument("--ny", type=int, required=True)
    ap.add_argument("--tol", type=float, default=1e-9, help="distance to a seam plane counted as on it")
    ap.add_argument("--expect-faces", type=int)
    ap.add_argument("--budget-tol", type=float, default=0.01)
    ap.add_argument("--max-seam-boundary", type=int)
    ap.add_argument("--max-non-manifold", type=int)
    ap.add_argument("--max-duplicates", type=int)
    ap.add_argument("--list", action="store_true", help="print each non-manifold edge")
    a = ap.parse_args()
    pts, tri = read_ply(a.mesh)
    e = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    e.sort(axis=1)
    key = e[:, 0] * (len(pts) + 1) + e[:, 1]
    uniq, counts = np.unique(key, return_counts=True)
    boundary = uniq[counts == 1]
    nonmanifold = int(np.sum(counts > 2))
    b0, b1 = boundary // (len(pts) + 1), boundary % (len(pts) + 1)

    def on_plane(c, origin, n):
        k = np.rint((c - origin) / a.size)
        inner = (k >= 1) & (k <= n - 1)
        return inner & (np.abs(c - (origin + k * a.size)) <= a.tol), k

    ox0, kx0 = on_plane(pts[b0, 0], a.origin[0], a.nx)
    ox1, kx1 = on_plane(pts[b1, 0], a.origin[0], a.nx)
    oy0, ky0 = on_plane(pts[b0, 1], a.origin[1], a.ny)
    oy1, ky1 = on_plane(pts[b1, 1], a.origin[1], a.ny)
    seam = (ox0 & ox1 & (kx0 == kx1)) | (oy0 & oy1 & (ky0 == ky1))
    seam_boundary = int(np.sum(seam))
    _, inv = np.unique(pts, axis=0, return_inverse=True)
    duplicates = len(pts) - int(inv.max() + 1 if len(pts) else 0)
    used = np.zeros(len(pts), bool)
    used[tri.ravel()] = True
    print(f"vertices {len(pts)}, faces {len(tri)}, boundary edges {len(boundary)}, "
          f"seam boundary edges {seam_boundary}, non-manifold edges {nonmanifold}, "
          f"duplicate vertices {duplicates}, unused vertices {int(np.sum(~used))}")
    if a.list:
        list_non_manifold(a, pts, tri, key, uniq[counts > 2], counts[counts > 2])
    ok = True
    if a.expect_faces is not None:
        err = (len(tri) - a.expect_faces) / max(1, a.expect_faces)
        print(f"face budget error {100 * err:+.3f}% (target {a.expect_faces})")
        ok &= abs(err) <= a.budget_tol
    if a.max_seam_boundary is not None:
        ok &= seam_boundary <= a.max_seam_boundary
    if a.max_non_manifold is not None:
        ok &= nonmanifold <= a.max_non_manifold
    if a.max_duplicates is not None:
        ok &= duplicates <= a.max_duplicates
    print("check: " + ("ok" if ok else "FAILED"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
