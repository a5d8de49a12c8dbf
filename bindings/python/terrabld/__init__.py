"""Python bindings (ctypes) of libterrabld: meshes, their validity report, mesh files.

    import terrabld
    m = terrabld.read_mesh("scene.ply")
    report = m.check()          # dict, the same as tbld-check's JSON
    m.write("scene.obj")
"""
import ctypes
import math
import json
import threading

from ._lib import CheckReport, PreviewOptions, ReadOptions, SceneOptions, WriteOptions, lib
from . import _hooks
from ._hooks import set_log, set_progress, set_threads, threads

__version__ = "0.1.0"
__all__ = ["Error", "InvalidArgument", "OutOfMemory", "FileError", "FormatError", "Canceled", "Unsupported",
           "InternalError", "Mesh", "read_mesh", "write_sionna", "write_gltf", "edges", "preview", "version", "LABELS",
           "MATERIALS", "set_log", "set_progress", "set_threads", "threads"]

LABELS = {0: "unknown", 1: "terrain", 2: "wall", 3: "roof", 4: "base"}
# The radio materials (TBLD_MATERIAL_*): ITU-R P.2040 names as Sionna RT knows them; 0 takes the label's default.
MATERIALS = {0: "none", 1: "concrete", 2: "brick", 3: "plasterboard", 4: "wood", 5: "glass", 6: "ceiling_board",
             7: "chipboard", 8: "plywood", 9: "marble", 10: "floorboard", 11: "metal", 12: "very_dry_ground",
             13: "medium_dry_ground", 14: "wet_ground"}
_MATERIAL_OF_NAME = {v: k for k, v in MATERIALS.items()}


def _material_codes(materials, n):
    """A C array of n material codes from codes or ITU names; InvalidArgument naming a bad one."""
    vals = list(materials.tolist() if hasattr(materials, "tolist") else materials)
    if len(vals) != n:
        raise InvalidArgument(-1, "materials: %d values for %d faces" % (len(vals), n))
    out = (ctypes.c_uint8 * max(n, 1))()
    for i, m in enumerate(vals):
        code = _MATERIAL_OF_NAME.get(m) if isinstance(m, str) else m
        if not isinstance(code, int) or not 0 <= code < len(MATERIALS):
            raise InvalidArgument(-1, "materials[%d]: %r is no material (one of %s)"
                                  % (i, m, ", ".join(list(MATERIALS.values())[1:])))
        out[i] = code
    return out


class Error(Exception):
    """A libterrabld call failed; .code is the TBLD_E* value, str() the library's message."""

    def __init__(self, code, message):
        super().__init__(message)
        self.code = code


class InvalidArgument(Error, ValueError): pass
class OutOfMemory(Error, MemoryError): pass
class FileError(Error, OSError): pass
class FormatError(Error, ValueError): pass
class Canceled(Error): pass
class Unsupported(Error): pass
class InternalError(Error): pass


_CLASSES = {-1: InvalidArgument, -2: OutOfMemory, -3: FileError, -4: FormatError, -8: Canceled,
            -9: Unsupported, -10: InternalError}


def version():
    """The loaded library's version string."""
    return lib.tbld_version_string().decode()


class _Ctx(threading.local):
    """One context per thread, as the C API asks, with the process's hooks (_hooks.py) on it."""

    def __init__(self):
        p = ctypes.c_void_p()
        if lib.tbld_context_new(ctypes.byref(p)) != 0:
            raise MemoryError("tbld_context_new failed")
        self.ptr = p
        self.gen = 0
        self._final = _finalizer(self, lib.tbld_context_free, p)


def _finalizer(obj, free, ptr):
    import weakref
    return weakref.finalize(obj, free, ptr)


_tls = _Ctx()


def _ctx():
    if _tls.gen != _hooks.STATE.gen:
        _tls.gen = _hooks.STATE.gen
        _hooks.apply(lib, _tls.ptr)
    return _tls.ptr


def _call(rc):
    failure = getattr(_hooks.STATE.failure, "exc", None)
    _hooks.STATE.failure.exc = None
    if rc != 0:
        if failure is not None and rc == -8:
            raise failure  # the progress callback's own exception canceled the call
        msg = lib.tbld_context_errmsg(_ctx()).decode(errors="replace") or lib.tbld_strerror(rc).decode()
        raise _CLASSES.get(rc, Error)(rc, msg)


def _flat(seq, ctype, width):
    """A contiguous C array from numpy arrays or nested sequences, and its row count."""
    try:
        import numpy as np
        if isinstance(seq, np.ndarray):
            np_type = {ctypes.c_double: np.float64, ctypes.c_uint32: np.uint32, ctypes.c_uint8: np.uint8,
                       ctypes.c_int32: np.int32}[ctype]
            a = np.ascontiguousarray(seq, dtype=np_type).reshape(-1)
            return (ctype * a.size).from_buffer_copy(a.tobytes()), a.size // width
    except ImportError:
        pass
    flat = [x for row in seq for x in row] if width > 1 else list(seq)
    return (ctype * len(flat))(*flat), len(flat) // width


_RANGES = {ctypes.c_uint32: (0, 2 ** 32 - 1), ctypes.c_uint8: (0, 255), ctypes.c_int32: (-2 ** 31, 2 ** 31 - 1)}


def _checked(name, seq, ctype, width, rows=None):
    """The C array of argument `name` (numpy array or nested sequences) and its row count, after checking it:
    rows of `width` numbers ((n, width) for width > 1), `rows` of them when given, integers within the C type's
    range for integer types (no float truncated), finite numbers for doubles. InvalidArgument naming it else."""
    def bad(why):
        return InvalidArgument(-1, "%s: %s" % (name, why))
    try:
        import numpy as np
        a = np.asarray(seq)
    except ImportError:
        np, a = None, None
    if np is not None:
        if a.dtype == object or a.dtype.kind not in "biuf":
            raise bad("not an array of numbers (dtype %s)" % a.dtype)
        if width > 1 and (a.ndim != 2 or a.shape[1] != width):
            raise bad("shape %s, want (n, %d)" % (a.shape, width))
        if width == 1 and a.ndim != 1:
            raise bad("shape %s, want (n,)" % (a.shape,))
        vals = a.reshape(-1)
    else:
        rows_ = list(seq)
        if width > 1 and any(len(r) != width for r in rows_):
            raise bad("a row does not have %d values" % width)
        vals = [x for r in rows_ for x in r] if width > 1 else rows_
    n = len(vals) // width
    if rows is not None and n != rows:
        raise bad("%d values for %d %s" % (n, rows, "triangles" if rows else "rows"))
    if np is not None:  # vectorised: the first bad value is named
        f = vals.astype(np.float64)
        if ctype in _RANGES:
            lo, hi = _RANGES[ctype]
            ok = np.isfinite(f) & (f == np.round(f)) & (f >= lo) & (f <= hi)
        else:
            ok = np.isfinite(f)
        if not ok.all():
            i = int(np.argmin(ok))
            x = vals[i].item()
            raise bad("value %r at %d is %s" % (x, i, "not an integer in %d..%d" % _RANGES[ctype] if ctype in _RANGES
                                                   else "not finite"))
        np_type = {ctypes.c_double: np.float64, ctypes.c_uint32: np.uint32, ctypes.c_uint8: np.uint8,
                   ctypes.c_int32: np.int32}[ctype]
        c = np.ascontiguousarray(vals.astype(np_type))
        return (ctype * max(c.size, 1)).from_buffer_copy(c.tobytes() if c.size else bytes(ctypes.sizeof(ctype))), n
    if ctype in _RANGES:
        lo, hi = _RANGES[ctype]
        for i, x in enumerate(vals):
            if isinstance(x, bool) or not math.isfinite(float(x)) or not float(x).is_integer() or not lo <= x <= hi:
                raise bad("value %r at %d is not an integer in %d..%d" % (x, i, lo, hi))
    else:
        for i, x in enumerate(vals):
            if not math.isfinite(float(x)):
                raise bad("value %r at %d is not finite" % (x, i))
    flat = [int(x) for x in vals] if ctype in _RANGES else [float(x) for x in vals]
    return (ctype * max(len(flat), 1))(*flat), n


class _Handle:
    """Owns one C object; freed when the last holder (a Mesh or an array view of it) goes away."""

    def __init__(self, ptr, free):
        self.ptr = ptr
        self._final = _finalizer(self, free, ptr)


class Mesh:
    """An immutable triangle mesh with a label and an object id per face (wraps tbld_mesh)."""

    def __init__(self, _ptr):
        self._h = _Handle(_ptr, lib.tbld_mesh_free)

    @property
    def _ptr(self):
        if self._h is None:
            raise ValueError("the mesh is closed")
        return self._h.ptr

    @classmethod
    def from_arrays(cls, vertices, triangles, labels=None, objects=None, materials=None):
        """vertices: (n, 3) floats; triangles: (m, 3) indices; labels/objects: m values or None; materials: m
        codes or ITU names (see MATERIALS) or None."""
        v, nv = _checked("vertices", vertices, ctypes.c_double, 3)
        t, nt = _checked("triangles", triangles, ctypes.c_uint32, 3)
        lab = _checked("labels", labels, ctypes.c_uint8, 1, nt)[0] if labels is not None else None
        obj = _checked("objects", objects, ctypes.c_int32, 1, nt)[0] if objects is not None else None
        mat = _material_codes(materials, nt) if materials is not None else None
        out = ctypes.c_void_p()
        _call(lib.tbld_mesh_new(_ctx(), v, nv, t, nt, lab, obj, ctypes.byref(out)))
        m = cls(out)
        return m.with_materials(mat) if mat is not None else m

    def with_materials(self, materials):
        """A copy with the faces' materials replaced (codes or ITU names, one per face; None: all 0)."""
        mat = None
        if materials is not None:
            mat = materials if isinstance(materials, ctypes.Array) else _material_codes(materials, self.num_triangles)
        out = ctypes.c_void_p()
        _call(lib.tbld_mesh_with_materials(_ctx(), self._ptr, mat, ctypes.byref(out)))
        return Mesh(out)

    def close(self):
        """Releases the mesh; its memory goes once no array view of it is left."""
        self._h = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def num_vertices(self):
        return lib.tbld_mesh_num_vertices(_ctx(), self._ptr)

    @property
    def num_triangles(self):
        return lib.tbld_mesh_num_triangles(_ctx(), self._ptr)

    def _view(self, fn, ctype, n, width):
        addr = fn(_ctx(), self._ptr)
        if not addr or n == 0:
            return []
        buf = (ctype * (n * width)).from_address(addr)
        buf._owner = self._h  # the view keeps the C mesh alive, even past close()
        try:
            import numpy as np
            a = np.ctypeslib.as_array(buf)
            a.flags.writeable = False
            return a.reshape(n, width) if width > 1 else a
        except ImportError:
            vals = list(buf)
            return [tuple(vals[i:i + width]) for i in range(0, len(vals), width)] if width > 1 else vals

    @property
    def vertices(self):
        """(n, 3) float64, read-only (a list of tuples without numpy)."""
        return self._view(lib.tbld_mesh_vertices, ctypes.c_double, self.num_vertices, 3)

    @property
    def triangles(self):
        return self._view(lib.tbld_mesh_triangles, ctypes.c_uint32, self.num_triangles, 3)

    @property
    def labels(self):
        return self._view(lib.tbld_mesh_labels, ctypes.c_uint8, self.num_triangles, 1)

    @property
    def objects(self):
        return self._view(lib.tbld_mesh_objects, ctypes.c_int32, self.num_triangles, 1)

    @property
    def materials(self):
        """The faces' material codes (MATERIALS; 0 where none was given: the label's default applies)."""
        return self._view(lib.tbld_mesh_materials, ctypes.c_uint8, self.num_triangles, 1)

    @property
    def material_names(self):
        """The ITU name each face is written with: its material, or its label's default."""
        return [MATERIALS[m or lib.tbld_material_of_label(lab)] for m, lab in zip(self.materials, self.labels)]

    @property
    def area(self):
        a = ctypes.c_double()
        _call(lib.tbld_mesh_area(_ctx(), self._ptr, ctypes.byref(a)))
        return a.value

    @property
    def bbox(self):
        b = (ctypes.c_double * 6)()
        _call(lib.tbld_mesh_bbox(_ctx(), self._ptr, b))
        return tuple(b)

    def _lists(self, fn):
        out = ctypes.c_void_p()
        _call(fn(_ctx(), self._ptr, ctypes.byref(out)))
        try:
            res = []
            for i in range(lib.tbld_lists_count(_ctx(), out)):
                n = lib.tbld_lists_size(_ctx(), out, i)
                res.append(list((ctypes.c_uint32 * n).from_address(lib.tbld_lists_items(_ctx(), out, i))))
            return res
        finally:
            lib.tbld_lists_free(out)

    def boundary_loops(self):
        """Ordered vertex lists, one per boundary loop."""
        return self._lists(lib.tbld_mesh_boundary_loops)

    def components(self):
        """Face index lists, one per connected component."""
        return self._lists(lib.tbld_mesh_components)

    def welded(self):
        """A copy with exactly coincident vertices merged."""
        out = ctypes.c_void_p()
        _call(lib.tbld_mesh_append(_ctx(), self._ptr, None, 1, ctypes.byref(out)))
        return Mesh(out)

    def translated(self, dx, dy, dz):
        out = ctypes.c_void_p()
        _call(lib.tbld_mesh_translate(_ctx(), self._ptr, dx, dy, dz, ctypes.byref(out)))
        return Mesh(out)

    def check(self):
        """The validity report as a dict (the same keys as tbld-check's JSON)."""
        rep = CheckReport(version=1)
        _call(lib.tbld_mesh_check(_ctx(), self._ptr, None, ctypes.byref(rep)))
        s = ctypes.c_void_p()
        _call(lib.tbld_check_report_json(_ctx(), ctypes.byref(rep), ctypes.byref(s)))
        try:
            return json.loads(ctypes.string_at(s).decode())
        finally:
            lib.tbld_free(s)

    def write(self, path, float32=False, origin=None):
        """Writes PLY/OBJ/STL/OFF/VRML by extension; origin (x, y, z) is subtracted and recorded."""
        o = WriteOptions(version=1, format=0, float32=int(bool(float32)), use_origin=int(origin is not None))
        if origin is not None:
            o.origin[:] = [float(x) for x in origin]
        _call(lib.tbld_mesh_write(_ctx(), self._ptr, str(path).encode(), ctypes.byref(o)))


def _scene_options(group, thickness, origin, crs):
    if group not in ("material", "object"):
        raise InvalidArgument(-1, "group: %r is neither 'material' nor 'object'" % (group,))
    o = SceneOptions(version=1, group=int(group == "object"), use_origin=int(origin is not None),
                     thickness=float(thickness), crs=None if crs is None else str(crs).encode())
    if origin is not None:
        o.origin[:] = [float(x) for x in origin]
    return o


def write_sionna(mesh, path, group="material", thickness=0.1, origin=None, crs=None):
    """Writes a Sionna RT / Mitsuba 3 scene: path is the XML file (.xml) or a folder (then path/scene.xml), with
    meshes/*.ply (float32, one per material, or per object and material with group="object") and a JSON sidecar
    beside it. origin (x, y, z) is subtracted from every coordinate (default: the bounding box's centre in x, y
    rounded to the metre, z 0); it and crs are recorded in the XML and the sidecar. Load it with
    sionna.rt.load_scene(path to the XML)."""
    o = _scene_options(group, thickness, origin, crs)
    _call(lib.tbld_scene_write_mitsuba(_ctx(), mesh._ptr, str(path).encode(), ctypes.byref(o)))


def write_gltf(mesh, path, group="material", origin=None, crs=None):
    """Writes a glTF 2.0 binary (.glb): a primitive per material (a mesh per object with group="object"), each
    material a PBR colour named after it, float32 positions less the origin (default as write_sionna), turned
    from z up to glTF's y up; the origin and crs in the asset's extras."""
    o = _scene_options(group, 0.1, origin, crs)
    _call(lib.tbld_scene_write_gltf(_ctx(), mesh._ptr, str(path).encode(), ctypes.byref(o)))


def preview(mesh, path, size=(1200, 800), azimuth=200.0, elevation=35.0, z_scale=1.0, by="material", whole=False):
    """Writes a PNG: a shaded oblique view of the mesh (its buildings with terrain around, or all of it with
    whole=True), faces coloured by material or, by="label", by label; the camera stands at azimuth degrees
    clockwise from north and looks elevation degrees down."""
    if by not in ("material", "label"):
        raise InvalidArgument(-1, "by: %r is neither 'material' nor 'label'" % (by,))
    o = PreviewOptions(version=1, width=int(size[0]), height=int(size[1]), azimuth_deg=float(azimuth),
                       elevation_deg=float(elevation), z_scale=float(z_scale), colour_by=int(by == "label"),
                       whole=int(bool(whole)))
    _call(lib.tbld_mesh_preview(_ctx(), mesh._ptr, str(path).encode(), ctypes.byref(o)))


def read_mesh(path, weld=False, apply_origin=True):
    """Reads PLY, OBJ, OFF or STL; raises FormatError naming the file and the problem."""
    o = ReadOptions(version=1, format=0, weld=int(bool(weld)), apply_origin=int(bool(apply_origin)))
    out = ctypes.c_void_p()
    _call(lib.tbld_mesh_read(_ctx(), str(path).encode(), ctypes.byref(o), ctypes.byref(out)))
    return Mesh(out)


from ._terrain import (Grid, read_grid, terrain_from_grid, Contours, slice_mesh, read_contours,  # noqa: E402,F401
                       terrain_from_contours, contours_to_grid)
from ._buildings import Footprints, read_footprints, extrude_buildings  # noqa: E402,F401
from ._ustar import ustar, solid_from_mesh, solids_union  # noqa: E402,F401
from ._simplify import simplify  # noqa: E402,F401
from ._edges import edges  # noqa: E402,F401
