"""python3 -m terrabld.run_tiles: a scene in tiles on Dask (a LocalCluster of --workers processes on this machine,
or the cluster at --scheduler), one mesh per tile plus an index, and with --stitch the welded shell."""
import argparse
import json
import os
import sys
import time

from . import Error, read_footprints, read_grid
from . import tiles as _tiles

DEMO = ("3318CD_clip_utm34s.tif", "fp_proj_z-ue.geojson", "EPSG:32734")
USAGE_TAIL = """
Every other flag goes to tbld-scene as it is (--max-error, --ground, --tol-buildings, ...; see tbld-scene --help).
Output: OUT_DIR/tile_I_J.ply and .json per tile, OUT_DIR/index.json, with --stitch OUT_DIR/stitched.ply.
A tile that fails is listed with its command and error; the others finish. A rerun builds only the tiles
that have no mesh yet. Exit status: 0 done, 1 a tile or the stitched shell failed, 2 bad usage or input."""


def _demo_dir():
    here = os.path.dirname(os.path.abspath(__file__))
    for d in (os.path.join(here, "..", "..", "..", "examples", "data", "capetown"),
              os.path.join(sys.prefix, "share", "terrabld", "data", "capetown")):
        if os.path.exists(os.path.join(d, DEMO[0])):
            return os.path.normpath(d)
    raise FileNotFoundError("the bundled demo data (examples/data/capetown) is not here")


def _parse(argv):
    p = argparse.ArgumentParser(prog="python3 -m terrabld.run_tiles", description=__doc__, epilog=USAGE_TAIL,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--dem", help="elevation grid (the seams lie on its sample lines)")
    p.add_argument("--footprints", help="building footprints (any OGR vector file)")
    p.add_argument("--contours", help="contour lines instead of a DEM: made into a grid of --cell metres first (by "
                   "tbld-grid, in this process), which is then tiled")
    p.add_argument("--cell", type=float, default=0, help="the grid's cell for --contours (metres)")
    p.add_argument("--footprints-crs", help="CRS of a footprint file that names none (also passed to tbld-scene)")
    p.add_argument("--demo", action="store_true", help="the bundled Cape Town sample")
    p.add_argument("--tile-size", type=float, required=True, help="metres; the seams move onto sample lines")
    p.add_argument("--region", default=None, help="X0,Y0,X1,Y1: tile only this rectangle (default the grid's extent)")
    p.add_argument("--tile-origin", default=None, help="X,Y where the seams' lattice starts (default the grid's "
                   "south-west sample)")
    p.add_argument("-o", dest="out", required=True, help="output folder")
    p.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes (default 2)")
    p.add_argument("--scheduler", help="a Dask scheduler's address (tcp://host:8786) instead of a LocalCluster")
    p.add_argument("--stitch", action="store_true", help="also weld the tiles into OUT_DIR/stitched.ply")
    p.add_argument("-q", "--quiet", action="store_true", help="only errors")
    args, scene = p.parse_known_args(argv)
    if args.demo:
        if args.dem or args.footprints:
            p.error("--demo takes its own inputs")
        d = _demo_dir()
        args.dem, args.footprints = os.path.join(d, DEMO[0]), os.path.join(d, DEMO[1])
        args.footprints_crs = args.footprints_crs or DEMO[2]
    if args.contours and (args.dem or not args.cell > 0):
        p.error("--contours takes --cell M (the grid the tiles are cut from) and no --dem")
    if not (args.dem or args.contours) or not args.footprints:
        p.error("give --dem (or --contours and --cell) and --footprints, or --demo")
    if args.tile_size <= 0 or args.workers < 1:
        p.error("--tile-size must be positive and --workers at least 1")
    if any(a in ("-o", "--tile", "--sionna", "--dem", "--grid", "--contours", "--flat-ground") for a in scene):
        p.error("the scene flags may not set -o, --tile, --sionna or another terrain: %s" % " ".join(scene))
    if args.footprints_crs:
        scene = ["--footprints-crs", args.footprints_crs] + scene
    return args, scene


def _plan(args, scene):
    grid = read_grid(args.dem)
    fp = read_footprints(args.footprints, crs=args.footprints_crs, target_crs=grid.crs or None,
                         skip_invalid="--skip-invalid" in scene, default_height=3.0)
    nx, ny, x0, y0, dx, dy = grid.geometry
    origin = (x0, y0)
    if args.tile_origin:
        origin = tuple(float(v) for v in args.tile_origin.split(","))
    region = tuple(float(v) for v in args.region.split(",")) if args.region else None
    if region:
        origin = region[:2] if not args.tile_origin else origin
    return _tiles.plan(grid, args.tile_size, fp, origin=origin, region=region)


def _contours_grid(args):
    """The contours' grid (tbld-grid --method tin), made once into OUT_DIR/contours_grid.tif."""
    import subprocess
    path = os.path.join(os.path.abspath(args.out), "contours_grid.tif")
    if not os.path.exists(path):
        prog = os.path.join(os.path.dirname(_tiles.scene_program()), "tbld-grid")
        p = subprocess.run([prog, "-q", "--contours", args.contours, "--cell", repr(args.cell), "--method", "tin",
                            "-o", path], capture_output=True, text=True)
        if p.returncode != 0:
            raise OSError(p.stderr.strip() or "tbld-grid failed (%d)" % p.returncode)
    return path


class _Bar:
    """One line per finished tile on stderr, with the share done."""

    def __init__(self, n, quiet):
        self.n, self.k, self.quiet, self.t0 = n, 0, quiet, time.time()

    def tile(self, rec):
        self.k += 1
        if self.quiet:
            return
        w = 30
        fill = int(w * self.k / max(self.n, 1))
        what = ("%s, %d triangles" % ("valid" if rec["check"]["valid"] else "NOT valid", rec["triangles"])
                if rec["status"] == "done" else "FAILED: " + rec["error"])
        sys.stderr.write("[%s%s] %d/%d tile %d,%d %s (%.1f s, %.0f MB)\n" % (
            "#" * fill, "." * (w - fill), self.k, self.n, rec["tile"][0], rec["tile"][1], what, rec["seconds"],
            rec["peak_rss_mb"]))


def _run(tasks, args, bar):
    """Runs the tasks on Dask; returns their records."""
    from distributed import Client, LocalCluster, as_completed
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    try:
        # the tiles with the most footprints first (their blocks are most of the work), so that the last tiles
        # to start are short ones and the workers finish together
        futures = [client.submit(t.run, key="tile-%d-%d-%s" % (t.tile.i, t.tile.j, os.path.abspath(args.out)),
                                 pure=False, priority=t.tile.footprints) for t in tasks]
        out = []
        for f in as_completed(futures):
            rec = f.result()
            bar.tile(rec)
            out.append(rec)
        return out
    finally:
        client.close()
        if cluster:
            cluster.close()


def main(argv=None):
    args, scene = _parse(sys.argv[1:] if argv is None else argv)
    try:
        os.makedirs(args.out, exist_ok=True)
        if args.contours:
            args.dem = _contours_grid(args)
        ni, nj, plan = _plan(args, scene)
    except (Error, OSError, ValueError) as e:
        sys.stderr.write("run_tiles: %s\n" % e)
        return 2
    tasks = [_tiles.TileTask(t, os.path.abspath(args.dem), os.path.abspath(args.footprints), os.path.abspath(args.out),
                             scene) for t in plan]
    todo = [t for t in tasks if not t.done()]
    bar = _Bar(len(todo), args.quiet)
    if not args.quiet:
        sys.stderr.write("run_tiles: %d x %d tiles of %g m, %d to build, on %s\n" % (
            ni, nj, args.tile_size, len(todo), args.scheduler or "a LocalCluster of %d workers" % args.workers))
    t0 = time.time()
    recs = {tuple(r["tile"]): r for r in _run(todo, args, bar)} if todo else {}
    for t in tasks:
        if (t.tile.i, t.tile.j) not in recs:
            with open(t.record_path) as f:
                recs[(t.tile.i, t.tile.j)] = json.load(f)
    index = {"dem": args.dem, "footprints": args.footprints, "tile_size": args.tile_size, "tiles_x": ni,
             "tiles_y": nj, "scene_flags": scene, "seconds": round(time.time() - t0, 3),
             "tiles": [recs[(t.tile.i, t.tile.j)] for t in tasks]}
    failed = [r for r in index["tiles"] if r["status"] != "done" or not r["check"]["valid"]]
    status = 1 if failed else 0
    if args.stitch and not failed:
        mesh, rep = _tiles.stitch([t.mesh_path for t in tasks])
        path = os.path.join(args.out, "stitched.ply")
        mesh.write(path)
        index["stitched"] = {"file": "stitched.ply", "vertices": mesh.num_vertices, "triangles": mesh.num_triangles,
                             "check": {"valid": bool(rep["valid"]), "border_loops": rep["boundary_loops"],
                                       "components": rep["components"]}}
        if not rep["valid"]:
            status = 1
        if not args.quiet:
            sys.stderr.write("run_tiles: stitched %d triangles, %d border loop(s): %s; written to %s\n" % (
                mesh.num_triangles, rep["boundary_loops"], "valid" if rep["valid"] else "NOT valid", path))
    elif args.stitch:
        sys.stderr.write("run_tiles: not stitched: %d tile(s) failed (rerun to build only those)\n" % len(failed))
    tmp = os.path.join(args.out, "index.json.tmp")
    with open(tmp, "w") as f:
        json.dump(index, f, indent=1)
    os.replace(tmp, os.path.join(args.out, "index.json"))
    for r in failed:
        sys.stderr.write("run_tiles: tile %d,%d failed: %s\n  command: %s\n" % (
            r["tile"][0], r["tile"][1], r.get("error", "not valid"), " ".join(r["command"])))
    return status


if __name__ == "__main__":
    sys.exit(main())
