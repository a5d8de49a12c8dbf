"""Diffraction edges (tbld_mesh_edges): the edges where two faces of the shell meet at an angle."""
import ctypes

from . import InvalidArgument, _call, _ctx
from ._lib import EdgesOptions, lib


class _Edge(ctypes.Structure):
    """struct tbld_edge (include/terrabld/mesh.h), fixed layout."""
    _fields_ = [("v", ctypes.c_uint32 * 2), ("face", ctypes.c_uint32 * 2), ("p", (ctypes.c_double * 3) * 2),
                ("normal", (ctypes.c_double * 3) * 2), ("label", ctypes.c_uint8 * 2),
                ("material", ctypes.c_uint8 * 2), ("wedge_deg", ctypes.c_double)]


def _dtype():
    import numpy as np
    return np.dtype({"names": ["v", "face", "p", "normal", "label", "material", "wedge_deg"],
                     "formats": [("<u4", 2), ("<u4", 2), ("<f8", (2, 3)), ("<f8", (2, 3)), ("u1", 2), ("u1", 2), "<f8"],
                     "offsets": [getattr(_Edge, n).offset for n in ("v", "face", "p", "normal", "label", "material",
                                                                    "wedge_deg")],
                     "itemsize": ctypes.sizeof(_Edge)})


def edges(mesh, min_turn_deg=10.0, path=None):
    """The diffraction edges of a shell: every edge shared by two faces whose wedge angle (the air's angle around
    it: 270 a convex right-angled edge, 90 a concave one) differs from 180 by more than min_turn_deg; never the
    border. A numpy structured array (fields v, face, p (2, 3), normal (2, 3), label, material, wedge_deg), or a
    list of dicts without numpy. path (.csv or .json) also writes them there."""
    if not 0 <= float(min_turn_deg) < 180:
        raise InvalidArgument(-1, "min_turn_deg: %r is not in [0, 180)" % (min_turn_deg,))
    o = EdgesOptions(version=1, min_turn_deg=float(min_turn_deg))
    h = ctypes.c_void_p()
    _call(lib.tbld_mesh_edges(_ctx(), mesh._ptr, ctypes.byref(o), ctypes.byref(h)))
    try:
        if path is not None:
            _call(lib.tbld_edges_write(_ctx(), h, str(path).encode()))
        n = lib.tbld_edges_count(_ctx(), h)
        raw = (_Edge * n).from_address(lib.tbld_edges_items(_ctx(), h)) if n else (_Edge * 0)()
        try:
            import numpy as np
            return np.frombuffer(bytes(raw), dtype=_dtype(), count=n).copy()
        except ImportError:
            return [{"v": tuple(e.v), "face": tuple(e.face), "p": [tuple(q) for q in e.p],
                     "normal": [tuple(q) for q in e.normal], "label": tuple(e.label), "material": tuple(e.material),
                     "wedge_deg": e.wedge_deg} for e in raw]
    finally:
        lib.tbld_edges_free(h)
