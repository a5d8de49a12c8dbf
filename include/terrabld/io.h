/* libterrabld: reading and writing meshes (PLY, OBJ, STL, OFF, VRML 2.0). */
#ifndef TERRABLD_IO_H
#define TERRABLD_IO_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** Mesh file formats (values fixed forever). \since 0.1 */
enum {
  TBLD_FORMAT_AUTO = 0, /**< from the file name's extension */
  TBLD_FORMAT_PLY = 1,  /**< .ply: binary little-endian on output; ASCII and both binaries on input */
  TBLD_FORMAT_OBJ = 2,  /**< .obj: Wavefront, a group per label and object */
  TBLD_FORMAT_STL = 3,  /**< .stl: binary on output; ASCII and binary on input (vertices welded) */
  TBLD_FORMAT_OFF = 4,  /**< .off: Geomview OFF */
  TBLD_FORMAT_VRML = 5  /**< .wrl: VRML 2.0 IndexedFaceSet, colour per label (output only) */
};

/** The format a path's extension names (case-insensitive), or TBLD_FORMAT_AUTO if none. \since 0.1 */
TBLD_API int tbld_format_from_path(const char *path);

/** Options of tbld_mesh_write(). \since 0.1 */
typedef struct tbld_write_options {
  unsigned int version; /**< TBLD_WRITE_OPTIONS_VERSION */
  int format;           /**< TBLD_FORMAT_*, AUTO (default) from the extension */
  int float32;          /**< PLY: 1 stores vertex coordinates as float32 (default 0: double) */
  int use_origin;       /**< 1: subtract origin from every vertex and record it in the file (default 0) */
  double origin[3];     /**< the local origin used when use_origin is 1 */
  TBLD_ABI_TEST_FIELD
} tbld_write_options;
#define TBLD_WRITE_OPTIONS_VERSION 1
#define TBLD_WRITE_OPTIONS_INIT {TBLD_WRITE_OPTIONS_VERSION, TBLD_FORMAT_AUTO, 0, 0, {0.0, 0.0, 0.0}}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_write_options_init(tbld_write_options *opts, unsigned int version);

/** Writes a mesh. The file is written to a temporary beside path and renamed into place, so on any error
 *  path is left as it was. opts may be NULL. \since 0.1 */
TBLD_API int tbld_mesh_write(tbld_context *ctx, const tbld_mesh *mesh, const char *path,
                             const tbld_write_options *opts);

/** How a scene writer makes shapes of the faces. \since 0.1 */
enum {
  TBLD_GROUP_MATERIAL = 0, /**< one shape per material */
  TBLD_GROUP_OBJECT = 1    /**< one shape per object and material (terrain faces, object -1, are one object) */
};

/** Options of the scene writers (tbld_scene_write_mitsuba(), tbld_scene_write_gltf()). \since 0.1 */
typedef struct tbld_scene_options {
  unsigned int version; /**< TBLD_SCENE_OPTIONS_VERSION */
  int group;            /**< TBLD_GROUP_MATERIAL (default) or TBLD_GROUP_OBJECT */
  int use_origin;       /**< 0 (default): the local origin is the centre of the mesh's bounding box in x and y,
                             rounded to the metre, and z 0; 1: origin below */
  double origin[3];     /**< the local origin when use_origin is 1 */
  double thickness;     /**< metres: the thickness of every itu-radio-material (default 0.1, as Sionna's scenes) */
  const char *crs;      /**< recorded with the origin (WKT, "EPSG:32633", ...); NULL (default): none known */
  TBLD_ABI_TEST_FIELD
} tbld_scene_options;
#define TBLD_SCENE_OPTIONS_VERSION 1
#define TBLD_SCENE_OPTIONS_INIT {TBLD_SCENE_OPTIONS_VERSION, TBLD_GROUP_MATERIAL, 0, {0.0, 0.0, 0.0}, 0.1, NULL}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_scene_options_init(tbld_scene_options *opts, unsigned int version);

/** Writes a Sionna RT / Mitsuba 3 scene: path is the scene's XML file (ending in .xml) or a directory (then
 *  path/scene.xml). Beside the XML: meshes/ID.ply, one binary little-endian float32 PLY per shape (its faces'
 *  vertices only), and a JSON sidecar of the same stem (origin, CRS, shapes). The XML has one
 *  itu-radio-material bsdf per material used and one shape per group of faces; every face is in exactly one
 *  shape, written with its material (its label's default when it has none). Coordinates are written less the
 *  local origin, which the XML (a comment) and the sidecar record. Every file is written to a temporary and
 *  renamed into place once all are written, so an error leaves no partial scene; the meshes an earlier scene's
 *  sidecar at the same place named and this one does not are then removed. \since 0.1 */
TBLD_API int tbld_scene_write_mitsuba(tbld_context *ctx, const tbld_mesh *mesh, const char *path,
                                      const tbld_scene_options *opts);

/** Writes a glTF 2.0 binary file (.glb): one mesh (one per object with TBLD_GROUP_OBJECT) with one primitive
 *  per material, each material a PBR colour named after its ITU name (with the name and thickness in its
 *  extras), float32 positions less the local origin, turned from z up to glTF's y up (glTF x, y, z = x, z, -y);
 *  the origin and the CRS in the asset's extras. It opens in Blender and in web viewers. Written to a temporary
 *  and renamed into place. \since 0.1 */
TBLD_API int tbld_scene_write_gltf(tbld_context *ctx, const tbld_mesh *mesh, const char *path,
                                   const tbld_scene_options *opts);

/** Writes diffraction edges (tbld_mesh_edges()) as CSV (.csv: a header row x0,y0,z0,x1,y1,z1,wedge_deg,
 *  label0,label1,material0,material1,nx0..nz1,face0,face1,v0,v1, then one row per edge) or JSON (.json: an
 *  object with "edges", each with p0, p1, wedge_deg, labels, materials, n0, n1, faces, vertices); labels and
 *  materials by name, numbers exact. Written to a temporary and renamed into place. \since 0.1 */
TBLD_API int tbld_edges_write(tbld_context *ctx, const tbld_edges *edges, const char *path);

/** What colours a preview's faces. \since 0.1 */
enum {
  TBLD_PREVIEW_MATERIAL = 0, /**< the face's material (its label's default when it has none) */
  TBLD_PREVIEW_LABEL = 1     /**< the face's label: terrain green, walls light grey, roofs red-brown */
};

/** Options of tbld_mesh_preview(). \since 0.1 */
typedef struct tbld_preview_options {
  unsigned int version; /**< TBLD_PREVIEW_OPTIONS_VERSION */
  int width, height;    /**< pixels (default 1200 x 800; 16 to 8192 each) */
  double azimuth_deg;   /**< where the camera stands, clockwise from north (default 200: south-south-west) */
  double elevation_deg; /**< how far it looks down (default 35; 90: straight down) */
  double z_scale;       /**< vertical exaggeration (default 1) */
  int colour_by;        /**< TBLD_PREVIEW_MATERIAL (default) or TBLD_PREVIEW_LABEL */
  int whole;            /**< 0 (default): frame the buildings (the faces not labelled terrain) with a margin of
                             terrain, or everything when there are none; 1: frame the whole mesh */
  TBLD_ABI_TEST_FIELD
} tbld_preview_options;
#define TBLD_PREVIEW_OPTIONS_VERSION 1
#define TBLD_PREVIEW_OPTIONS_INIT {TBLD_PREVIEW_OPTIONS_VERSION, 1200, 800, 200.0, 35.0, 1.0, TBLD_PREVIEW_MATERIAL, 0}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_preview_options_init(tbld_preview_options *opts, unsigned int version);

/** Draws a shaded oblique view of the mesh (orthographic, its buildings or all of it in the frame, lit from the
 *  north-west)
 *  with faces coloured by material or label, and writes it as PNG (through GDAL: TBLD_EUNSUPPORTED in a build
 *  without it). Written to a temporary and renamed into place. \since 0.1 */
TBLD_API int tbld_mesh_preview(tbld_context *ctx, const tbld_mesh *mesh, const char *path,
                               const tbld_preview_options *opts);

/** Options of tbld_mesh_read(). \since 0.1 */
typedef struct tbld_read_options {
  unsigned int version; /**< TBLD_READ_OPTIONS_VERSION */
  int format;           /**< TBLD_FORMAT_*, AUTO (default) from the extension */
  int weld;             /**< 1: merge exactly coincident vertices (always done for STL); default 0 */
  int apply_origin;     /**< 1 (default): add back a local origin recorded by tbld_mesh_write() */
  TBLD_ABI_TEST_FIELD
} tbld_read_options;
#define TBLD_READ_OPTIONS_VERSION 1
#define TBLD_READ_OPTIONS_INIT {TBLD_READ_OPTIONS_VERSION, TBLD_FORMAT_AUTO, 0, 1}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_read_options_init(tbld_read_options *opts, unsigned int version);

/** Reads a mesh from PLY, OBJ, OFF or STL. Polygons are split into triangle fans. Labels and object ids
 *  written by tbld_mesh_write() come back (PLY face properties "label" and "object"; OBJ groups).
 *  A malformed file gives TBLD_EFORMAT with the file, the line or element and the reason; an unreadable
 *  one TBLD_EIO. The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_read(tbld_context *ctx, const char *path, const tbld_read_options *opts,
                            tbld_mesh **out);

TBLD_END_DECLS

#endif /* TERRABLD_IO_H */
