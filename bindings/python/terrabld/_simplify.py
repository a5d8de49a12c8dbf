"""Simplification (wraps tbld_mesh_simplify): flat polygons and terrain TINs, triangulated again."""
import ctypes

from . import Mesh, _call, _ctx
from ._lib import LABELS, ClusterOptions, SimplifyOptions, SimplifyReport, TriangulateOptions, lib


def simplify(mesh, tol=0.1, angle=2.0, tol_terrain=0.0, tol_buildings=0.0, by_object=True, terrain_tin=True,
             min_angle=1.0, max_area=0.0, max_edge=0.0):
    """Mesh simplified within tol metres (tol_terrain for terrain faces, tol_buildings for walls, roofs and
    bases, when > 0): near-coplanar faces (normals within angle degrees) become flat polygons, terrain height
    fields greedy TINs, each triangulated again (min_angle: Delaunay refinement to that angle where the input
    allows; by default 1 degree, so that no face is a needle the input does not force: report["slivers"]
    counts those left, report["slivers_forced"] those the input forces). Returns (Mesh, report)."""
    c, q = ClusterOptions(), TriangulateOptions()
    o = SimplifyOptions(1, ctypes.pointer(c), ctypes.pointer(q))
    c.version, c.angle_tol, c.dist_tol, c.by_object, c.terrain_tin = 1, angle, tol, int(bool(by_object)), int(bool(terrain_tin))
    c.label_tol[LABELS["terrain"]] = tol_terrain
    for name in ("wall", "roof", "base"):
        c.label_tol[LABELS[name]] = tol_buildings
    q.version, q.min_angle, q.max_area, q.max_edge = 1, min_angle, max_area, max_edge
    rep = SimplifyReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_mesh_simplify(_ctx(), mesh._ptr, ctypes.byref(o), ctypes.byref(out), ctypes.byref(rep)))
    return Mesh(out), {name: getattr(rep, name) for name, _ in rep._fields_}
