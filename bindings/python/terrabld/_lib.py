"""Loading libterrabld and the table of C prototypes (every function's argtypes and restype)."""
import ctypes
import ctypes.util
import os

EXPECTED_MAJOR_MINOR = (0, 1)


class CheckReport(ctypes.Structure):
    """struct tbld_check_report, version 1 (include/terrabld/check.h)."""

    _fields_ = [("version", ctypes.c_uint)] + [(n, ctypes.c_uint64) for n in (
        "vertices", "triangles", "edges", "unreferenced_vertices", "boundary_edges", "boundary_loops",
        "nonmanifold_edges", "nonmanifold_vertices", "inconsistent_edges", "degenerate_faces",
        "duplicate_faces", "self_intersections")] + [("self_intersections_checked", ctypes.c_int)] + [
        (n, ctypes.c_uint64) for n in ("tjunctions", "components")] + [
        (n, ctypes.c_double) for n in ("min_angle_deg", "median_angle_deg", "area", "signed_volume")] + [
        ("bbox", ctypes.c_double * 6), ("valid", ctypes.c_int), ("closed", ctypes.c_int),
        ("single_border", ctypes.c_int), ("ex_nonmanifold_edge", ctypes.c_uint32 * 2),
        ("ex_nonmanifold_vertex", ctypes.c_uint32), ("ex_inconsistent_edge", ctypes.c_uint32 * 2),
        ("ex_degenerate_face", ctypes.c_uint32), ("ex_duplicate_face", ctypes.c_uint32 * 2),
        ("ex_intersection", ctypes.c_uint32 * 2), ("ex_tjunction", ctypes.c_uint32 * 3),
        ("slivers", ctypes.c_uint64)]


class WriteOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("format", ctypes.c_int), ("float32", ctypes.c_int),
                ("use_origin", ctypes.c_int), ("origin", ctypes.c_double * 3)]


class SceneOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("group", ctypes.c_int), ("use_origin", ctypes.c_int),
                ("origin", ctypes.c_double * 3), ("thickness", ctypes.c_double), ("crs", ctypes.c_char_p)]


class EdgesOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("min_turn_deg", ctypes.c_double)]


class PreviewOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("width", ctypes.c_int), ("height", ctypes.c_int),
                ("azimuth_deg", ctypes.c_double), ("elevation_deg", ctypes.c_double), ("z_scale", ctypes.c_double),
                ("colour_by", ctypes.c_int), ("whole", ctypes.c_int)]


class ReadOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("format", ctypes.c_int), ("weld", ctypes.c_int),
                ("apply_origin", ctypes.c_int)]


class GridGeometry(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("nx", ctypes.c_size_t), ("ny", ctypes.c_size_t),
                ("x0", ctypes.c_double), ("y0", ctypes.c_double), ("dx", ctypes.c_double), ("dy", ctypes.c_double)]


class GridReadOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("band", ctypes.c_int), ("terrain_rgb", ctypes.c_int),
                ("assume_crs", ctypes.c_char_p), ("target_crs", ctypes.c_char_p), ("keep_geographic", ctypes.c_int)]


class TerrainOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("max_error", ctypes.c_double), ("max_triangles", ctypes.c_size_t),
                ("voids", ctypes.c_int), ("use_window", ctypes.c_int), ("window", ctypes.c_double * 4),
                ("keep_border", ctypes.c_int)]


class GridDeviation(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("max_error", ctypes.c_double), ("rms_error", ctypes.c_double),
                ("worst_sample", ctypes.c_size_t), ("covered", ctypes.c_size_t), ("uncovered", ctypes.c_size_t)]


class ContoursReadOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("format", ctypes.c_int), ("layer", ctypes.c_char_p),
                ("elev_attr", ctypes.c_char_p)]


class ContourTerrainOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("use_bounds", ctypes.c_int), ("bounds", ctypes.c_double * 4),
                ("snap", ctypes.c_double), ("densify", ctypes.c_double), ("remove_flat", ctypes.c_int),
                ("boundary", ctypes.c_void_p), ("boundary_points", ctypes.c_size_t)]


class ContourTerrainReport(ctypes.Structure):
    _fields_ = ([("version", ctypes.c_uint)] +
                [(n, ctypes.c_size_t) for n in ("contours_in", "contours", "joined", "duplicates", "closed", "open",
                                                "dangling", "spots", "spots_outside", "regions", "summits",
                                                "ambiguous", "flat_found", "flat_left", "inserted")] +
                [(n, ctypes.c_double) for n in ("interval", "seconds_clean", "seconds_cdt", "seconds_heights")])


class ContoursGridOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("method", ctypes.c_int), ("cell", ctypes.c_double),
                ("use_bounds", ctypes.c_int), ("bounds", ctypes.c_double * 4), ("neighbours", ctypes.c_size_t),
                ("terrain", ctypes.POINTER(ContourTerrainOptions))]


class ContoursGridReport(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("nx", ctypes.c_size_t), ("ny", ctypes.c_size_t),
                ("points", ctypes.c_size_t), ("model", ctypes.c_int)] + \
               [(n, ctypes.c_double) for n in ("nugget", "sill", "range", "exponent", "fit_rms", "seconds")]


class FootprintsReadOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("height_attr", ctypes.c_char_p), ("levels_attr", ctypes.c_char_p),
                ("floor_height", ctypes.c_double), ("min_height_attr", ctypes.c_char_p),
                ("default_height", ctypes.c_double), ("crs", ctypes.c_char_p), ("target_crs", ctypes.c_char_p),
                ("skip_invalid", ctypes.c_int), ("keep_geographic", ctypes.c_int),
                ("material_attr", ctypes.c_char_p), ("roof_material_attr", ctypes.c_char_p),
                ("material_map", ctypes.c_char_p)]


class ExtrudeOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("ground", ctypes.c_int), ("percentile", ctypes.c_double),
                ("base_margin", ctypes.c_double), ("skip_outside", ctypes.c_int), ("flat_ground", ctypes.c_double),
                ("snap", ctypes.c_double), ("roof_tol", ctypes.c_double), ("use_clip", ctypes.c_int),
                ("clip", ctypes.c_double * 4)]


class UstarReport(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint)] + [(n, ctypes.c_size_t) for n in (
        "patches_a", "kept_a", "patches_b", "kept_b", "faces_a", "faces_b", "b_untouched_kept", "b_untouched_dropped")]


class SolidOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("plane_tol", ctypes.c_double), ("extend_bottom", ctypes.c_int),
                ("bottom_z", ctypes.c_double), ("name", ctypes.c_char_p)]


class SolidReport(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("holes", ctypes.c_size_t), ("closed_holes", ctypes.c_size_t),
                ("open_holes", ctypes.c_size_t), ("flipped", ctypes.c_int)]


class UnionOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("skip_invalid", ctypes.c_int), ("touch_gap", ctypes.c_double),
                ("repair_alpha", ctypes.c_double), ("repair_offset", ctypes.c_double),
                ("object_names", ctypes.POINTER(ctypes.c_char_p)), ("num_object_names", ctypes.c_size_t)]


class UnionReport(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint)] + [(n, ctypes.c_size_t) for n in (
        "solids", "left_out", "groups", "joined", "pieces", "separated", "not_joined", "grown", "repaired")]


LABELS = {"unknown": 0, "terrain": 1, "wall": 2, "roof": 3, "base": 4}
LABEL_SLOTS = 16  # TBLD_LABEL_SLOTS


class ClusterOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("angle_tol", ctypes.c_double), ("dist_tol", ctypes.c_double),
                ("by_object", ctypes.c_int), ("label_tol", ctypes.c_double * LABEL_SLOTS), ("terrain_tin", ctypes.c_int)]


class TriangulateOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("min_angle", ctypes.c_double), ("max_area", ctypes.c_double),
                ("max_edge", ctypes.c_double), ("keep_border", ctypes.c_int)]


class SimplifyOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("cluster", ctypes.POINTER(ClusterOptions)),
                ("quality", ctypes.POINTER(TriangulateOptions))]


class SimplifyReport(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint)] + [(n, ctypes.c_size_t) for n in ("faces_in", "faces_out", "polygons", "contours", "heightfields",
                                                 "kept", "steiner")] + [
        ("min_angle", ctypes.c_double), ("below_min_angle", ctypes.c_size_t), ("capped", ctypes.c_size_t),
        ("tin_max_err", ctypes.c_double), ("seconds_cluster", ctypes.c_double), ("seconds_triangulate", ctypes.c_double),
        ("slivers", ctypes.c_size_t), ("slivers_forced", ctypes.c_size_t)]


class TilingOptions(ctypes.Structure):
    _fields_ = [("version", ctypes.c_uint), ("region", ctypes.c_double * 4), ("tile_size", ctypes.c_double),
                ("origin", ctypes.c_double * 2), ("clearance", ctypes.c_double)]


P = ctypes.c_void_p
PP = ctypes.POINTER(ctypes.c_void_p)
I, SZ, D = ctypes.c_int, ctypes.c_size_t, ctypes.c_double
CHARP = ctypes.c_char_p
# the callbacks of tbld_context_set_log and tbld_context_set_progress
LOG_FN = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_int, ctypes.c_char_p)
PROGRESS_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_double, ctypes.c_char_p)

# name: (argtypes, restype). restype is always set.
PROTOTYPES = {
    "tbld_version_number": ([], ctypes.c_uint),
    "tbld_version_string": ([], CHARP),
    "tbld_strerror": ([I], CHARP),
    "tbld_context_new": ([PP], I),
    "tbld_context_free": ([P], None),
    "tbld_context_errcode": ([P], I),
    "tbld_context_errmsg": ([P], CHARP),
    "tbld_context_set_threads": ([P, I], I),
    "tbld_context_threads": ([P], I),
    "tbld_context_set_log": ([P, LOG_FN, P, I], None),
    "tbld_context_set_progress": ([P, PROGRESS_FN, P], None),
    "tbld_free": ([P], None),
    "tbld_mesh_new": ([P, P, SZ, P, SZ, P, P, PP], I),
    "tbld_mesh_free": ([P], None),
    "tbld_mesh_num_vertices": ([P, P], SZ),
    "tbld_mesh_num_triangles": ([P, P], SZ),
    "tbld_mesh_vertices": ([P, P], P),
    "tbld_mesh_triangles": ([P, P], P),
    "tbld_mesh_labels": ([P, P], P),
    "tbld_mesh_objects": ([P, P], P),
    "tbld_mesh_materials": ([P, P], P),
    "tbld_mesh_with_materials": ([P, P, P, PP], I),
    "tbld_material_of_label": ([I], I),
    "tbld_mesh_append": ([P, P, P, ctypes.c_uint, PP], I),
    "tbld_mesh_translate": ([P, P, D, D, D, PP], I),
    "tbld_mesh_bbox": ([P, P, ctypes.POINTER(D)], I),
    "tbld_mesh_area": ([P, P, ctypes.POINTER(D)], I),
    "tbld_mesh_boundary_loops": ([P, P, PP], I),
    "tbld_mesh_components": ([P, P, PP], I),
    "tbld_lists_free": ([P], None),
    "tbld_lists_count": ([P, P], SZ),
    "tbld_lists_size": ([P, P, SZ], SZ),
    "tbld_lists_items": ([P, P, SZ], P),
    "tbld_mesh_check": ([P, P, P, ctypes.POINTER(CheckReport)], I),
    "tbld_check_report_json": ([P, ctypes.POINTER(CheckReport), PP], I),
    "tbld_mesh_write": ([P, P, CHARP, ctypes.POINTER(WriteOptions)], I),
    "tbld_scene_write_mitsuba": ([P, P, CHARP, ctypes.POINTER(SceneOptions)], I),
    "tbld_scene_write_gltf": ([P, P, CHARP, ctypes.POINTER(SceneOptions)], I),
    "tbld_mesh_edges": ([P, P, ctypes.POINTER(EdgesOptions), PP], I),
    "tbld_mesh_preview": ([P, P, CHARP, ctypes.POINTER(PreviewOptions)], I),
    "tbld_edges_count": ([P, P], SZ),
    "tbld_edges_items": ([P, P], P),
    "tbld_edges_free": ([P], None),
    "tbld_edges_write": ([P, P, CHARP], I),
    "tbld_mesh_read": ([P, CHARP, ctypes.POINTER(ReadOptions), PP], I),
    "tbld_grid_new": ([P, ctypes.POINTER(GridGeometry), P, SZ, I, ctypes.POINTER(D), PP], I),
    "tbld_grid_free": ([P], None),
    "tbld_grid_get_geometry": ([P, P, ctypes.POINTER(GridGeometry)], I),
    "tbld_grid_values": ([P, P], P),
    "tbld_grid_num_voids": ([P, P], SZ),
    "tbld_grid_crs": ([P, P], CHARP),
    "tbld_grid_set_crs": ([P, P, CHARP], I),
    "tbld_grid_read": ([P, CHARP, ctypes.POINTER(GridReadOptions), PP], I),
    "tbld_grid_reproject": ([P, P, CHARP, PP], I),
    "tbld_terrain_from_grid": ([P, P, ctypes.POINTER(TerrainOptions), PP], I),
    "tbld_grid_deviation_measure": ([P, P, P, ctypes.POINTER(GridDeviation)], I),
    "tbld_mesh_slice": ([P, P, D, D, PP], I),
    "tbld_contours_free": ([P], None),
    "tbld_contours_count": ([P, P], SZ),
    "tbld_contours_points": ([P, P, SZ, ctypes.POINTER(SZ)], P),
    "tbld_contours_elevation": ([P, P, SZ], D),
    "tbld_contours_is_closed": ([P, P, SZ], I),
    "tbld_contours_write": ([P, P, CHARP, I, CHARP], I),
    "tbld_contours_new": ([P, SZ, P, P, P, P, SZ, P, PP], I),
    "tbld_contours_spots": ([P, P, ctypes.POINTER(SZ)], P),
    "tbld_contours_crs": ([P, P], CHARP),
    "tbld_contours_read": ([P, CHARP, ctypes.POINTER(ContoursReadOptions), PP], I),
    "tbld_terrain_from_contours": ([P, P, ctypes.POINTER(ContourTerrainOptions), PP,
                                    ctypes.POINTER(ContourTerrainReport)], I),
    "tbld_contours_to_grid": ([P, P, ctypes.POINTER(ContoursGridOptions), PP, ctypes.POINTER(ContoursGridReport)], I),
    "tbld_grid_write": ([P, P, CHARP], I),
    "tbld_footprints_new": ([P, CHARP, PP], I),
    "tbld_footprints_free": ([P], None),
    "tbld_footprints_add": ([P, P, CHARP, P, P, SZ, D, D], I),
    "tbld_footprints_count": ([P, P], SZ),
    "tbld_footprints_id": ([P, P, SZ], CHARP),
    "tbld_footprints_height": ([P, P, SZ], D),
    "tbld_footprints_height_rule": ([P, P, SZ], I),
    "tbld_footprints_read": ([P, CHARP, ctypes.POINTER(FootprintsReadOptions), PP], I),
    "tbld_buildings_extrude": ([P, P, P, P, ctypes.POINTER(ExtrudeOptions), PP], I),
    "tbld_solid_from_mesh": ([P, P, ctypes.POINTER(SolidOptions), PP, ctypes.POINTER(SolidReport)], I),
    "tbld_ustar": ([P, P, P, I, I, PP, ctypes.POINTER(UstarReport)], I),
    "tbld_solids_union": ([P, P, ctypes.POINTER(UnionOptions), PP, ctypes.POINTER(UnionReport)], I),
    "tbld_mesh_simplify": ([P, P, ctypes.POINTER(SimplifyOptions), PP, ctypes.POINTER(SimplifyReport)], I),
    "tbld_mesh_with_objects": ([P, P, P, PP], I),
    "tbld_tiling_new": ([P, ctypes.POINTER(TilingOptions), P, P, PP], I),
    "tbld_tiling_free": ([P], None),
    "tbld_tiling_count": ([P, P, ctypes.POINTER(SZ), ctypes.POINTER(SZ)], I),
    "tbld_tiling_rect": ([P, P, SZ, SZ, ctypes.POINTER(D)], I),
    "tbld_footprints_select": ([P, P, ctypes.POINTER(D), D, PP, P], I),
    "tbld_tile_join": ([P, P, P, ctypes.POINTER(D), PP, ctypes.POINTER(UstarReport)], I),
    "tbld_tiles_stitch": ([P, P, SZ, PP, ctypes.POINTER(CheckReport)], I),
}


def _c_size(lib, name):
    """The size libterrabld writes for version 1 of struct tbld_<name>: what tbld_<name>_init(s, 1) changes
    in a buffer filled with a marker byte, taking two markers (a written byte may equal one of them)."""
    init = getattr(lib, "tbld_%s_init" % name)
    init.argtypes, init.restype = [ctypes.c_void_p, ctypes.c_uint], ctypes.c_int
    room, size = 4096, 0  # far more than any of these structs
    for mark in (0xA5, 0x5A):
        buf = (ctypes.c_ubyte * room)(*([mark] * room))
        if init(buf, 1) != 0:
            raise ImportError("libterrabld refuses version 1 of tbld_%s" % name)
        size = max(size, len(bytes(buf).rstrip(bytes([mark]))))
    return size


def check_struct_sizes(lib, mirrors=None):
    """Raises ImportError when a ctypes mirror of a versioned C struct (the Structure classes of this module,
    named as the C struct in CamelCase) does not have the size the loaded library uses for it."""
    if mirrors is None:
        mirrors = [t for t in globals().values() if isinstance(t, type) and issubclass(t, ctypes.Structure)]
    for t in mirrors:
        name = "".join("_" + c.lower() if c.isupper() else c for c in t.__name__).lstrip("_")
        got = _c_size(lib, name)
        if got != ctypes.sizeof(t):
            raise ImportError("terrabld: the binding's tbld_%s has %d bytes, the loaded libterrabld's %d: the package "
                              "and the library do not match" % (name, ctypes.sizeof(t), got))


def _candidates():
    env = os.environ.get("TERRABLD_LIBRARY")
    if env:
        yield env
    here = os.path.dirname(os.path.abspath(__file__))
    rels = ["libterrabld.so.0"]
    try:  # installed by cmake: the library's folder relative to this package
        from . import _install
        rels.insert(0, os.path.join(_install.LIBDIR, "libterrabld.so.0"))
    except ImportError:
        pass
    for rel in rels:
        p = os.path.join(here, rel)
        if os.path.exists(p):
            yield p
    found = ctypes.util.find_library("terrabld")
    yield found or "libterrabld.so.0"


def load():
    errors = []
    for path in _candidates():
        try:
            lib = ctypes.CDLL(path)
            break
        except OSError as e:
            errors.append("%s: %s" % (path, e))
    else:
        raise ImportError("libterrabld not found (set TERRABLD_LIBRARY): " + "; ".join(errors))
    for name, (args, res) in PROTOTYPES.items():
        fn = getattr(lib, name)
        fn.argtypes = args
        fn.restype = res
    v = lib.tbld_version_number()
    major, minor = v // 10000, v // 100 % 100
    if major != EXPECTED_MAJOR_MINOR[0] or minor < EXPECTED_MAJOR_MINOR[1]:
        raise ImportError("libterrabld %s is loaded but this package needs %d.%d or a later 0.x" % (
            lib.tbld_version_string().decode(), *EXPECTED_MAJOR_MINOR))
    check_struct_sizes(lib)
    return lib


lib = load()
