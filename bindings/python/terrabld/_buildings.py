"""Building footprints and their extrusion (wraps tbld_footprints and tbld_buildings_extrude)."""
import ctypes
import math

from . import InvalidArgument, Mesh, _call, _ctx, _Handle
from ._lib import ExtrudeOptions, FootprintsReadOptions, lib

GROUND = {"min": 0, "mean": 1, "max": 2, "median": 3, "absolute": 5}


class Footprints:
    """Validated footprint polygons with ids and heights."""

    def __init__(self, _ptr):
        self._h = _Handle(_ptr, lib.tbld_footprints_free)

    @classmethod
    def new(cls, crs=None):
        out = ctypes.c_void_p()
        _call(lib.tbld_footprints_new(_ctx(), crs.encode() if crs else None, ctypes.byref(out)))
        return cls(out)

    def add(self, rings, height=math.nan, min_height=0.0, id=None):
        """rings: the outer ring then holes, each a sequence of (x, y); repaired or refused (InvalidArgument)."""
        pts = [float(c) for ring in rings for p in ring for c in p[:2]]
        xy = (ctypes.c_double * len(pts))(*pts)
        sizes = (ctypes.c_size_t * len(rings))(*[len(r) for r in rings])
        _call(lib.tbld_footprints_add(_ctx(), self._h.ptr, id.encode() if id else None, xy, sizes, len(rings),
                                      height, min_height))

    def __len__(self):
        return lib.tbld_footprints_count(_ctx(), self._h.ptr)

    def info(self, i):
        """(id, height, rule) of footprint i; rule as TBLD_HEIGHT_* (1 attribute, 2 levels, 3 default, ...)."""
        return (lib.tbld_footprints_id(_ctx(), self._h.ptr, i).decode(),
                lib.tbld_footprints_height(_ctx(), self._h.ptr, i),
                lib.tbld_footprints_height_rule(_ctx(), self._h.ptr, i))


def read_footprints(path, height_attr=None, levels_attr=None, floor_height=3.0, default_height=None, crs=None,
                    target_crs=None, skip_invalid=False, material_attr=None, roof_material_attr=None,
                    material_map=None):
    """Footprints from any OGR vector file (GeoJSON, Shapefile, GPKG, OSM, a zip of them); material_attr and
    roof_material_attr name the attributes of the walls' and roofs' radio materials (OSM "building:material",
    "roof:material"), material_map a table file mapping their values to ITU names."""
    enc = lambda s: str(s).encode() if s else None  # noqa: E731
    o = FootprintsReadOptions(version=1, height_attr=enc(height_attr), levels_attr=enc(levels_attr),
                              floor_height=floor_height, min_height_attr=None,
                              default_height=default_height if default_height else -1.0, crs=enc(crs),
                              target_crs=enc(target_crs), skip_invalid=int(bool(skip_invalid)), keep_geographic=0,
                              material_attr=enc(material_attr), roof_material_attr=enc(roof_material_attr),
                              material_map=enc(material_map))
    out = ctypes.c_void_p()
    _call(lib.tbld_footprints_read(_ctx(), str(path).encode(), ctypes.byref(o), ctypes.byref(out)))
    return Footprints(out)


def extrude_buildings(footprints, terrain=None, ground="mean", base_margin=1.0, flat_ground=0.0, snap=0.01,
                      skip_outside=False, roof_tol=0.1):
    """Closed solids (Mesh) on a terrain Grid or Mesh (or flat ground); ground: min/mean/max/median/pNN/absolute."""
    from ._terrain import Grid
    if terrain is not None and not isinstance(terrain, (Grid, Mesh)):
        raise InvalidArgument(-1, "terrain: %r is neither a Grid nor a Mesh (read a file with read_grid or read_mesh)"
                              % (terrain,))
    if not isinstance(ground, str) or not (ground in GROUND or (ground.startswith("p") and ground[1:].isdigit())):
        raise InvalidArgument(-1, "ground: %r is none of %s or pNN" % (ground, ", ".join(sorted(GROUND))))
    pct = 50.0
    if ground.startswith("p"):
        g, pct = 4, float(ground[1:])
    else:
        g = GROUND[ground]
    o = ExtrudeOptions(version=1, ground=g, percentile=pct, base_margin=base_margin,
                       skip_outside=int(bool(skip_outside)), flat_ground=flat_ground, snap=snap,
                       roof_tol=roof_tol)
    grid = terrain._h.ptr if isinstance(terrain, Grid) else None
    mesh = terrain._ptr if isinstance(terrain, Mesh) else None
    out = ctypes.c_void_p()
    _call(lib.tbld_buildings_extrude(_ctx(), footprints._h.ptr, grid, mesh, ctypes.byref(o), ctypes.byref(out)))
    return Mesh(out)
