"""A region in tiles: plan the seams (tbld_tiling), build one tile (a picklable task running tbld-scene --tile, so
a Dask worker needs nothing but the files), stitch the tiles into one shell (tbld_tiles_stitch)."""
import ctypes
import json
import os
import shutil
import subprocess
import time

from . import InvalidArgument, Mesh, _call, _ctx, read_mesh
from ._lib import CheckReport, TilingOptions, lib

__all__ = ["Tile", "plan", "TileTask", "stitch", "scene_program"]


class Tile:
    """Tile (i, j) of a plan: i along x from the west, j along y from the south; rect = (xmin, ymin, xmax, ymax),
    whose sides are the very doubles its neighbours' are."""

    def __init__(self, i, j, rect, footprints=0):
        self.i, self.j, self.rect = i, j, tuple(rect)
        self.footprints = footprints  # how many footprints it needs (its blocks'): a measure of its work

    @property
    def name(self):
        return "tile_%d_%d" % (self.i, self.j)

    def __repr__(self):
        return "Tile(%d, %d, %r)" % (self.i, self.j, self.rect)


def plan(grid, tile_size, footprints=None, region=None, origin=(0.0, 0.0), clearance=0.01):
    """The tiles of region (xmin, ymin, xmax, ymax; None: the grid's extent) in tiles of tile_size metres: seams on
    the grid's sample lines, clear of the footprints' corners by clearance. Returns (ni, nj, [Tile, ...])."""
    if not tile_size or tile_size <= 0:
        raise InvalidArgument(-1, "tile_size must be positive, got %r" % (tile_size,))
    o = TilingOptions(version=1, tile_size=float(tile_size), clearance=float(clearance))
    o.region[:] = [float(v) for v in region] if region else [0.0] * 4
    o.origin[:] = [float(v) for v in origin]
    out = ctypes.c_void_p()
    _call(lib.tbld_tiling_new(_ctx(), ctypes.byref(o), grid._h.ptr, footprints._h.ptr if footprints else None,
                              ctypes.byref(out)))
    try:
        ni, nj = ctypes.c_size_t(), ctypes.c_size_t()
        _call(lib.tbld_tiling_count(_ctx(), out, ctypes.byref(ni), ctypes.byref(nj)))
        tiles = []
        for j in range(nj.value):
            for i in range(ni.value):
                r = (ctypes.c_double * 4)()
                _call(lib.tbld_tiling_rect(_ctx(), out, i, j, r))
                tiles.append(Tile(i, j, tuple(r), _needed(footprints, r)))
        return ni.value, nj.value, tiles
    finally:
        lib.tbld_tiling_free(out)


def _needed(footprints, rect):
    """The number of footprints tile rect needs (tbld_footprints_select, as tbld-scene --tile selects them)."""
    if footprints is None:
        return 0
    sel = ctypes.c_void_p()
    _call(lib.tbld_footprints_select(_ctx(), footprints._h.ptr, rect, 0.005 + 1e-6, ctypes.byref(sel), None))
    try:
        return lib.tbld_footprints_count(_ctx(), sel)
    finally:
        lib.tbld_footprints_free(sel)


def scene_program():
    """The tbld-scene beside the loaded library (the build tree's bin/, an install's bin/), or on PATH."""
    env = os.environ.get("TERRABLD_SCENE")
    if env:
        return env
    libdir = os.path.dirname(os.path.abspath(lib._name))
    for rel in ("../bin", "../../bin"):
        p = os.path.normpath(os.path.join(libdir, rel, "tbld-scene"))
        if os.access(p, os.X_OK):
            return p
    found = shutil.which("tbld-scene")
    if not found:
        raise FileNotFoundError("tbld-scene not found beside %s nor on PATH (set TERRABLD_SCENE)" % lib._name)
    return found


class TileTask:
    """Builds one tile: runs tbld-scene --tile on the inputs (file paths) with the scene's other flags, writes
    out_dir/<tile>.ply and out_dir/<tile>.json (what the index lists). Picklable; run() returns that record, with
    status "done" or "failed" (and the error and the command), never raising for a tile that fails."""

    def __init__(self, tile, dem, footprints, out_dir, scene_args=(), program=None):
        self.tile, self.dem, self.footprints = tile, str(dem), str(footprints)
        self.out_dir, self.scene_args, self.program = str(out_dir), list(scene_args), program

    @property
    def mesh_path(self):
        return os.path.join(self.out_dir, self.tile.name + ".ply")

    @property
    def record_path(self):
        return os.path.join(self.out_dir, self.tile.name + ".json")

    def done(self):
        """Whether an earlier run left this tile's mesh and record (a rerun skips it)."""
        if not (os.path.exists(self.mesh_path) and os.path.exists(self.record_path)):
            return False
        with open(self.record_path) as f:
            return json.load(f).get("status") == "done"

    def command(self):
        rect = ",".join(repr(float(v)) for v in self.tile.rect)  # repr: the shortest string that reads back bit-exact
        return [self.program or scene_program(), "--dem", self.dem, "--footprints", self.footprints, *self.scene_args,
                "--tile", rect, "-o", self.mesh_path]

    def run(self):
        t0 = time.time()
        cmd = self.command()
        rec = {"tile": [self.tile.i, self.tile.j], "bbox": list(self.tile.rect), "origin": list(self.tile.rect[:2]),
               "footprints": self.tile.footprints, "file": os.path.basename(self.mesh_path), "command": cmd}
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        err = proc.stderr.read().decode(errors="replace")
        _, status, usage = os.wait4(proc.pid, 0)
        proc.returncode = os.waitstatus_to_exitcode(status)
        peak = [ln.split("peak memory")[1].split()[0] for ln in err.splitlines() if "peak memory" in ln]
        rec.update(seconds=round(time.time() - t0, 3), exit=proc.returncode,
                   peak_rss_mb=float(peak[-1]) if peak else round(usage.ru_maxrss / 1024.0, 1))
        if proc.returncode != 0:
            lines = [ln for ln in err.splitlines() if ln.strip()]
            rec.update(status="failed", error=lines[-1] if lines else "exit %d" % proc.returncode)
        else:
            m = read_mesh(self.mesh_path)
            r = m.check()
            rec.update(status="done", vertices=m.num_vertices, triangles=m.num_triangles,
                       check={"valid": bool(r["valid"]), "border_loops": r["boundary_loops"],
                              "components": r["components"]})
        tmp = self.record_path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(rec, f, indent=1)
        os.replace(tmp, self.record_path)
        return rec


def stitch(meshes):
    """One shell of the tile meshes (Mesh objects or paths): vertices at the same position welded, then checked.
    Returns (Mesh, check report as a dict)."""
    ms = [m if isinstance(m, Mesh) else read_mesh(m) for m in meshes]
    arr = (ctypes.c_void_p * max(len(ms), 1))(*[m._ptr for m in ms])
    rep = CheckReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_tiles_stitch(_ctx(), arr, len(ms), ctypes.byref(out), ctypes.byref(rep)))
    return Mesh(out), {f: getattr(rep, f) if not hasattr(getattr(rep, f), "__len__") else list(getattr(rep, f))
                       for f, _ in CheckReport._fields_}
