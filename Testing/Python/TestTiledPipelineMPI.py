#!/usr/bin/python3
"""The tiled pipeline under MPI (Examples/Python/pvbatch_tiled_pipeline.py): the same scan in
2 x 2 tiles with pvbatch alone (1 process) and under `mpirun -np N pvbatch --symmetric`; the
merged mesh and every per-tile mesh must be the same bytes for every N, their sorted vertices
and faces the same (an md5 independent of write order), and the merged mesh must pass the
numpy seam check (no boundary edge on a seam, no duplicate vertex, the global budget within
1%). A missing input under mpirun must fail on every rank, in time, and write nothing.

  TestTiledPipelineMPI.py --pvbatch PV --mpirun MPIRUN --script S --check CHECK --input SCAN
                          --workdir DIR [--ranks 2 4]"""
import argparse
import hashlib
import os
import re
import shutil
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Benchmarks"))
from check_tiled_mesh import read_ply  # noqa: E402


def run(cmd, env, timeout=600):
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       timeout=timeout, text=True)
    print(p.stdout[-4000:], flush=True)
    return p


def sorted_md5(path):
    """md5 of the mesh with vertices sorted and faces renumbered, rotated and sorted."""
    v, f = read_ply(path)
    order = np.lexsort(v.T[::-1])
    rank = np.empty(len(order), dtype=np.int64)
    rank[order] = np.arange(len(order))
    faces = rank[f]
    faces = np.array([np.roll(t, -int(np.argmin(t))) for t in faces], dtype=np.int64)
    faces = faces[np.lexsort(faces.T[::-1])]
    h = hashlib.md5()
    h.update(np.ascontiguousarray(v[order], dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(faces, dtype="<i8").tobytes())
    return h.hexdigest(), len(v), len(f)


def outputs(d):
    files = [os.path.join(d, "merged.ply")] + sorted(
        os.path.join(d, "tiles", x) for x in os.listdir(os.path.join(d, "tiles")))
    return {os.path.relpath(x, d): open(x, "rb").read() for x in files}


def main():
    ap = argparse.ArgumentParser()
    for a in ("pvbatch", "mpirun", "script", "check", "input", "workdir"):
        ap.add_argument("--" + a, required=True)
    ap.add_argument("--ranks", type=int, nargs="+", default=[2])
    a = ap.parse_args()
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    args = [a.script, a.input, None, "--tile-size", "24", "--tile-margin", "3", "--depth", "8",
            "--keep", "0.2", "--trim", "1", "--threads", "1"]
    failures = []
    results = {}
    for n in [1] + a.ranks:
        out = os.path.join(a.workdir, "np%d" % n)
        cmd_args = list(args)
        cmd_args[2] = out
        cmd = [a.pvbatch] + cmd_args if n == 1 else \
            [a.mpirun, "-np", str(n), a.pvbatch, "--symmetric"] + cmd_args
        p = run(cmd, env)
        if p.returncode != 0:
            failures.append("N=%d: exit %d" % (n, p.returncode))
            continue
        m = re.search(r"done: (mpi \((\d+) processes|single process).*origin (\S+) (\S+), "
                      r"size (\S+)\), (\d+) run.*\(target (\d+)\)", p.stdout)
        if not m:
            failures.append("N=%d: no summary line" % n)
            continue
        if n > 1 and m.group(2) != str(n):
            failures.append("N=%d: ran on %s processes" % (n, m.group(2)))
        if m.group(6) != "4":
            failures.append("N=%d: %s tiles run, expected 4" % (n, m.group(6)))
        leftovers = [x for x in os.listdir(out) if x.startswith(".urbanmesh_tiles_")]
        if leftovers:
            failures.append("N=%d: scratch folder left: %s" % (n, leftovers))
        results[n] = outputs(out)
        digest, nv, nf = sorted_md5(os.path.join(out, "merged.ply"))
        print("N=%d: merged %d vertices, %d faces, sorted md5 %s" % (n, nv, nf, digest))
        results[n]["sorted"] = digest.encode()
        c = run([sys.executable, a.check, os.path.join(out, "merged.ply"), "--origin",
                 m.group(3), m.group(4), "--size", m.group(5), "--nx", "2", "--ny", "2",
                 "--max-seam-boundary", "0", "--max-duplicates", "0",
                 "--expect-faces", m.group(7), "--budget-tol", "0.01"], env)
        if c.returncode != 0:
            failures.append("N=%d: the merged mesh failed the seam check" % n)
    if 1 in results:
        for n in a.ranks:
            if n not in results:
                continue
            if set(results[n]) != set(results[1]):
                failures.append("N=%d wrote %s, N=1 wrote %s" % (
                    n, sorted(results[n]), sorted(results[1])))
            for name in results[1]:
                if results[n].get(name) != results[1][name]:
                    failures.append("N=%d: %s differs from N=1" % (n, name))

    # Bad input under MPI: every rank exits non-zero, nothing is written, no hang.
    bad = os.path.join(a.workdir, "bad")
    cmd_args = list(args)
    cmd_args[1] = os.path.join(a.workdir, "no-such-scan.ply")
    cmd_args[2] = bad
    try:
        p = run([a.mpirun, "-np", str(a.ranks[0]), a.pvbatch, "--symmetric"] + cmd_args, env,
                timeout=120)
        if p.returncode == 0:
            failures.append("missing input: exit 0")
        if "does not exist" not in p.stdout:
            failures.append("missing input: no 'does not exist' message")
        if os.path.exists(os.path.join(bad, "merged.ply")):
            failures.append("missing input: merged.ply written")
    except subprocess.TimeoutExpired:
        failures.append("missing input: hung")

    for f in failures:
        print("FAIL: " + f)
    if failures:
        return 1
    print("OK: outputs identical for N = %s, seams closed" % ([1] + a.ranks))
    return 0


if __name__ == "__main__":
    sys.exit(main())
