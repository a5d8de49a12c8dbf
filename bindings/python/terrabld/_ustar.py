"""U* and the union of solids (wraps tbld_ustar, tbld_solid_from_mesh and tbld_solids_union)."""
import ctypes

from . import InvalidArgument, Mesh, _call, _ctx
from ._lib import SolidOptions, SolidReport, UnionOptions, UnionReport, UstarReport, lib

SIDES = {"pos": 1, "neg": -1}


def _fields(rep):
    return {name: getattr(rep, name) for name, _ in rep._fields_ if name != "version"}


def ustar(a, b, keep_a="pos", keep_b="pos"):
    """U*: the part of Mesh a on side keep_a ("pos": where b's normals point, or "neg") of b and the part of b on
    side keep_b of a, stitched. Terrain + buildings: a = terrain, b = solids, both "pos". Returns (Mesh, report)."""
    if keep_a not in SIDES or keep_b not in SIDES:
        raise InvalidArgument(-1, "keep_a and keep_b must be 'pos' or 'neg', not %r, %r" % (keep_a, keep_b))
    rep = UstarReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_ustar(_ctx(), a._ptr, b._ptr, SIDES[keep_a], SIDES[keep_b], ctypes.byref(out), ctypes.byref(rep)))
    return Mesh(out), _fields(rep)


def solid_from_mesh(parts, bottom_z=None, plane_tol=0.05, name=None):
    """One building's third-party Mesh made a closed solid (welded, planar holes capped, normals outward; with
    bottom_z, an open bottom extended down to it first); name (its file, its id) is what the warnings call it.
    Returns (Mesh, report)."""
    o = SolidOptions(version=1, plane_tol=plane_tol, extend_bottom=int(bottom_z is not None),
                     bottom_z=bottom_z if bottom_z is not None else 0.0,
                     name=None if name is None else str(name).encode())
    rep = SolidReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_solid_from_mesh(_ctx(), parts._ptr, ctypes.byref(o), ctypes.byref(out), ctypes.byref(rep)))
    return Mesh(out), _fields(rep)


def solids_union(solids, skip_invalid=False, touch_gap=0.001, repair_alpha=3.0, repair_offset=0.05, names=None):
    """The union of the closed solids in one Mesh (each connected piece a solid; they may overlap or share
    walls; an unfit one is replaced by its alpha wrap unless repair_alpha is 0). names[i] (a building's file or
    id) is what the warnings and errors call the solids of object i. Returns (Mesh, report)."""
    o = UnionOptions(version=1, skip_invalid=int(bool(skip_invalid)), touch_gap=touch_gap, repair_alpha=repair_alpha,
                     repair_offset=repair_offset)
    if names is not None:
        if isinstance(names, (str, bytes)):
            raise InvalidArgument(-1, "names must be a sequence of names, one per object id, not one string")
        arr = (ctypes.c_char_p * len(names))(*[str(n).encode() for n in names])
        o.object_names, o.num_object_names = arr, len(names)
    rep = UnionReport(version=1)
    out = ctypes.c_void_p()
    _call(lib.tbld_solids_union(_ctx(), solids._ptr, ctypes.byref(o), ctypes.byref(out), ctypes.byref(rep)))
    return Mesh(out), _fields(rep)
