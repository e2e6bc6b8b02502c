"""The tiled UrbanMesh pipeline with its tiles spread over MPI ranks (ParaView flavour):

    PYTHONPATH=<build>/lib/python3/dist-packages LD_LIBRARY_PATH=<build>/lib \\
      mpirun -np N pvbatch --symmetric pvbatch_tiled_pipeline.py SCAN.ply|xyz|las OUTDIR \\
      --tile-size M [--tile-margin M] [--depth D] [--keep F | --faces N] [--trim D]
      [--threads T] [--no-features] [--quiet]

writes OUTDIR/merged.ply (all tiles welded, binary PLY) and OUTDIR/tiles/tile_<i>_<j>.ply.
Tiles go to ranks by their points (largest first, to the least loaded rank); the output is the same bytes for every N (vtkUrbanMeshTiledPipeline).
--symmetric is needed: without it pvbatch runs the script on rank 0 only. Also runs without
mpirun (one process). Exit status 0 on success, 1 when the pipeline failed, 2 for bad usage."""
import argparse
import os
import sys


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("input")
    parser.add_argument("outdir")
    parser.add_argument("--tile-size", type=float, required=True)
    parser.add_argument("--tile-margin", type=float, default=-1)
    parser.add_argument("--depth", type=int, default=8)
    parser.add_argument("--keep", type=float, default=0.1)
    parser.add_argument("--faces", type=int, default=-1)
    parser.add_argument("--trim", type=float, default=0)
    parser.add_argument("--threads", type=int, default=0)
    parser.add_argument("--no-features", action="store_true")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args()

    try:
        from urbanmesh import vtkUrbanMeshTiledPipeline
    except ImportError as e:
        print("cannot import urbanmesh (%s): put <build>/lib/python3/dist-packages on PYTHONPATH "
              "and <build>/lib on LD_LIBRARY_PATH" % e, file=sys.stderr)
        return 2
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    controller = vtkMultiProcessController.GetGlobalController()
    ranks = controller.GetNumberOfProcesses() if controller else 1
    rank = controller.GetLocalProcessId() if controller else 0
    if ranks > 1:
        # Every rank must call Execute(): in pvbatch's default mode the other ranks never run
        # this script and rank 0 would wait for them for ever.
        from paraview.modules.vtkRemotingCore import vtkProcessModule
        pm = vtkProcessModule.GetProcessModule()
        if pm is not None and not pm.GetSymmetricMPIMode():
            print("pvbatch_tiled_pipeline.py: run pvbatch with --symmetric under mpirun",
                  file=sys.stderr)
            return 2

    p = vtkUrbanMeshTiledPipeline()
    p.SetInputFileName(args.input)
    p.SetOutputFileName(os.path.join(args.outdir, "merged.ply"))
    p.SetTileDirectory(os.path.join(args.outdir, "tiles"))
    p.SetTileSize(args.tile_size)
    p.SetTileMargin(args.tile_margin)
    p.SetDepth(args.depth)
    p.SetKeep(args.keep)
    p.SetTargetFaces(args.faces)
    p.SetTrimDistance(args.trim)
    p.SetThreads(args.threads)
    p.SetFeatures(not args.no_features)
    p.SetVerbose(not args.quiet)
    ok = p.Execute()
    if rank == 0:
        print("%s: %s; %d x %d tiles (origin %.17g %.17g, size %.17g), %d run (%d skipped); "
              "faces %d (target %d), vertices %d, seam boundary edges %d"
              % ("done" if ok else "FAILED", p.GetParallelMode(), p.GetTilesX(), p.GetTilesY(),
                 p.GetOriginX(), p.GetOriginY(), p.GetTileEdge(), p.GetTilesRun(),
                 p.GetTilesSkipped(), p.GetFinalFaces(), p.GetGlobalTargetFaces(),
                 p.GetFinalVertices(), p.GetSeamBoundaryEdges()))
    sys.stdout.flush()
    return 0 if ok else 1


if __name__ == "__main__":
    status = main()
    if status:
        # sys.exit(0) would skip pvbatch's MPI_Finalize, and mpirun would report a failure.
        sys.exit(status)
