"""Grids, terrain shells and contour lines (wraps tbld_grid, tbld_terrain_from_grid, tbld_mesh_slice,
tbld_contours_read, tbld_terrain_from_contours, tbld_contours_to_grid)."""
import ctypes

from . import InvalidArgument, Mesh, _call, _ctx, _flat, _Handle
from ._lib import (ContoursGridOptions, ContoursGridReport, ContoursReadOptions, ContourTerrainOptions,
                   ContourTerrainReport, GridDeviation, GridGeometry, GridReadOptions, TerrainOptions, lib)

VOIDS = {"holes": 0, "fill": 1}
CONTOUR_FORMATS = {None: 0, "dxf": 1, "txt": 2, "geojson": 3}


class Grid:
    """An immutable elevation raster; samples at (x0 + i*dx, y0 + j*dy), j from the south, NaN = void."""

    def __init__(self, _ptr):
        self._h = _Handle(_ptr, lib.tbld_grid_free)

    @classmethod
    def from_array(cls, heights, x0=0.0, y0=0.0, dx=1.0, dy=1.0, north_first=True, nodata=None, crs=None):
        """heights: rows of equal length (numpy 2-D array or nested lists), the northern row first by default."""
        rows = [list(r) for r in heights] if not hasattr(heights, "shape") else None
        ny = len(heights) if rows is not None else heights.shape[0]
        nx = len(rows[0]) if rows is not None else heights.shape[1]
        v, n = _flat(heights if rows is None else rows, ctypes.c_double, nx)
        if n != ny:
            raise ValueError("heights must be %d rows of %d values" % (ny, nx))
        g = GridGeometry(version=1, nx=nx, ny=ny, x0=x0, y0=y0, dx=dx, dy=dy)
        nd = ctypes.byref(ctypes.c_double(nodata)) if nodata is not None else None
        out = ctypes.c_void_p()
        _call(lib.tbld_grid_new(_ctx(), ctypes.byref(g), v, nx, 0 if north_first else 1, nd, ctypes.byref(out)))
        grid = cls(out)
        if crs:
            _call(lib.tbld_grid_set_crs(_ctx(), out, crs.encode()))
        return grid

    @property
    def geometry(self):
        """(nx, ny, x0, y0, dx, dy)."""
        g = GridGeometry(version=1)
        _call(lib.tbld_grid_get_geometry(_ctx(), self._h.ptr, ctypes.byref(g)))
        return g.nx, g.ny, g.x0, g.y0, g.dx, g.dy

    @property
    def values(self):
        """Read-only (ny, nx) numpy view, southern row first, NaN for voids."""
        import numpy as np
        nx, ny = self.geometry[:2]
        buf = (ctypes.c_double * (nx * ny)).from_address(lib.tbld_grid_values(_ctx(), self._h.ptr))
        buf._owner = self._h  # the view keeps the C grid alive
        a = np.ctypeslib.as_array(buf).reshape(ny, nx)
        a.flags.writeable = False
        return a

    @property
    def num_voids(self):
        return lib.tbld_grid_num_voids(_ctx(), self._h.ptr)

    @property
    def crs(self):
        """WKT, or '' when unknown."""
        return lib.tbld_grid_crs(_ctx(), self._h.ptr).decode()

    def reprojected(self, crs=None):
        """A copy in crs (EPSG:N, WKT) or, by default for degrees, in the UTM zone of its centre."""
        out = ctypes.c_void_p()
        _call(lib.tbld_grid_reproject(_ctx(), self._h.ptr, crs.encode() if crs else None, ctypes.byref(out)))
        return Grid(out)

    def write(self, path):
        """.asc (built in) or .tif (GeoTIFF, needs GDAL), written whole or not at all."""
        _call(lib.tbld_grid_write(_ctx(), self._h.ptr, str(path).encode()))

    def deviation(self, mesh):
        """(max, rms, uncovered): vertical distance from every sample to the mesh above/below it."""
        d = GridDeviation(version=1)
        _call(lib.tbld_grid_deviation_measure(_ctx(), self._h.ptr, mesh._ptr, ctypes.byref(d)))
        return d.max_error, d.rms_error, d.uncovered


def read_grid(path, band=1, terrain_rgb=False, assume_crs=None, crs=None, keep_geographic=False):
    """Reads .asc (built in) or any GDAL raster; degree grids are reprojected to UTM unless told not to."""
    o = GridReadOptions(version=1, band=band, terrain_rgb=int(bool(terrain_rgb)),
                        assume_crs=assume_crs.encode() if assume_crs else None,
                        target_crs=crs.encode() if crs else None, keep_geographic=int(bool(keep_geographic)))
    out = ctypes.c_void_p()
    _call(lib.tbld_grid_read(_ctx(), str(path).encode(), ctypes.byref(o), ctypes.byref(out)))
    return Grid(out)


def terrain_from_grid(grid, max_error=0.0, max_triangles=0, voids="holes", window=None):
    """The terrain shell of a grid: full resolution by default, adaptive with max_error/max_triangles."""
    if voids not in VOIDS:
        raise InvalidArgument(-1, "voids: %r is none of %s" % (voids, ", ".join(sorted(VOIDS))))
    o = TerrainOptions(version=1, max_error=max_error, max_triangles=max_triangles, voids=VOIDS[voids],
                       use_window=int(window is not None))
    if window is not None:
        o.window[:] = [float(x) for x in window]
    out = ctypes.c_void_p()
    _call(lib.tbld_terrain_from_grid(_ctx(), grid._h.ptr, ctypes.byref(o), ctypes.byref(out)))
    return Mesh(out)


class Contours:
    """Contour polylines: a list of (elevation, closed, (n, 3) numpy array of points)."""

    def __init__(self, _ptr):
        self._h = _Handle(_ptr, lib.tbld_contours_free)

    def __len__(self):
        return lib.tbld_contours_count(_ctx(), self._h.ptr)

    def __getitem__(self, i):
        import numpy as np
        if not 0 <= i < len(self):
            raise IndexError(i)
        n = ctypes.c_size_t()
        p = lib.tbld_contours_points(_ctx(), self._h.ptr, i, ctypes.byref(n))
        pts = np.array(np.ctypeslib.as_array((ctypes.c_double * (3 * n.value)).from_address(p))).reshape(-1, 3)
        return (lib.tbld_contours_elevation(_ctx(), self._h.ptr, i),
                bool(lib.tbld_contours_is_closed(_ctx(), self._h.ptr, i)), pts)

    @classmethod
    def from_lines(cls, lines, spots=()):
        """lines: (elevation, closed, [(x, y), ...]) each; spots: (x, y, z) spot heights."""
        lines = list(lines)
        n = len(lines)
        npts = (ctypes.c_size_t * max(n, 1))(*[len(p) for _, _, p in lines])
        flat = [c for _, _, p in lines for q in p for c in (float(q[0]), float(q[1]))]
        xy = (ctypes.c_double * max(len(flat), 1))(*flat)
        elev = (ctypes.c_double * max(n, 1))(*[float(e) for e, _, _ in lines])
        closed = (ctypes.c_uint8 * max(n, 1))(*[1 if c else 0 for _, c, _ in lines])
        sp = [float(c) for q in spots for c in q[:3]]
        spa = (ctypes.c_double * max(len(sp), 1))(*sp)
        out = ctypes.c_void_p()
        _call(lib.tbld_contours_new(_ctx(), n, npts, xy, elev, closed, len(sp) // 3, spa, ctypes.byref(out)))
        return cls(out)

    @property
    def spots(self):
        """The spot heights, an (n, 3) numpy array."""
        import numpy as np
        n = ctypes.c_size_t()
        p = lib.tbld_contours_spots(_ctx(), self._h.ptr, ctypes.byref(n))
        if not n.value:
            return np.zeros((0, 3))
        return np.array(np.ctypeslib.as_array((ctypes.c_double * (3 * n.value)).from_address(p))).reshape(-1, 3)

    @property
    def crs(self):
        """WKT, or '' when unknown."""
        c = lib.tbld_contours_crs(_ctx(), self._h.ptr)
        return c.decode() if c else ""

    def write(self, path, crs=None):
        """DXF, plain text or GeoJSON by extension (.dxf, .txt, .geojson)."""
        _call(lib.tbld_contours_write(_ctx(), self._h.ptr, str(path).encode(), 0, crs.encode() if crs else None))


def slice_mesh(mesh, interval, base=0.0):
    """Contour lines of a mesh at base + k*interval."""
    out = ctypes.c_void_p()
    _call(lib.tbld_mesh_slice(_ctx(), mesh._ptr, base, interval, ctypes.byref(out)))
    return Contours(out)


def read_contours(path, layer=None, elev_attr=None):
    """Contour lines from DXF, the text format or any vector file GDAL reads (Shapefile, GeoJSON, GPKG, GML)."""
    o = ContoursReadOptions(version=1, format=0, layer=layer.encode() if layer else None,
                            elev_attr=elev_attr.encode() if elev_attr else None)
    out = ctypes.c_void_p()
    _call(lib.tbld_contours_read(_ctx(), str(path).encode(), ctypes.byref(o), ctypes.byref(out)))
    return Contours(out)


def _terrain_options(bounds, snap, densify, remove_flat):
    o = ContourTerrainOptions(version=1, use_bounds=int(bounds is not None), snap=snap, densify=densify,
                              remove_flat=int(bool(remove_flat)))
    if bounds is not None:
        o.bounds[:] = [float(x) for x in bounds]
    return o


def terrain_from_contours(contours, bounds=None, snap=0.0, densify=0.0, remove_flat=True):
    """(mesh, report dict): the terrain shell of contour lines, closed against the bounds rectangle."""
    o = _terrain_options(bounds, snap, densify, remove_flat)
    r = ContourTerrainReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_terrain_from_contours(_ctx(), contours._h.ptr, ctypes.byref(o), ctypes.byref(out), ctypes.byref(r)))
    return Mesh(out), {name: getattr(r, name) for name, _ in r._fields_ if name != "version"}


GRID_METHODS = {"tin": 0, "kriging": 1}
VARIOGRAMS = {0: "spherical", 1: "exponential", 2: "power"}


def contours_to_grid(contours, cell, method="tin", bounds=None, neighbours=4):
    """(grid, report dict): a grid sampled every cell from the contour TIN or by ordinary kriging."""
    o = ContoursGridOptions(version=1, method=GRID_METHODS[method], cell=cell, use_bounds=int(bounds is not None),
                            neighbours=neighbours)
    to = _terrain_options(None, 0.0, 0.0, True)  # kept alive for the call
    o.terrain = ctypes.pointer(to)
    if bounds is not None:
        o.bounds[:] = [float(x) for x in bounds]
    r = ContoursGridReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_contours_to_grid(_ctx(), contours._h.ptr, ctypes.byref(o), ctypes.byref(out), ctypes.byref(r)))
    rep = {name: getattr(r, name) for name, _ in r._fields_ if name != "version"}
    rep["model"] = VARIOGRAMS.get(rep["model"], rep["model"])
    return Grid(out), rep
