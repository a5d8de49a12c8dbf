"""Grids, terrain shells and contour lines (wraps tbld_grid, tbld_terrain_from_grid, tbld_mesh_slice)."""
import ctypes

from . import Mesh, _call, _ctx, _flat, _Handle
from ._lib import GridDeviation, GridGeometry, GridReadOptions, TerrainOptions, lib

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

    def write(self, path, crs=None):
        """DXF, plain text or GeoJSON by extension (.dxf, .txt, .geojson)."""
        _call(lib.tbld_contours_write(_ctx(), self._h.ptr, str(path).encode(), 0, crs.encode() if crs else None))


def slice_mesh(mesh, interval, base=0.0):
    """Contour lines of a mesh at base + k*interval."""
    out = ctypes.c_void_p()
    _call(lib.tbld_mesh_slice(_ctx(), mesh._ptr, base, interval, ctypes.byref(out)))
    return Contours(out)
