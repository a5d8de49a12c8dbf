/* libterrabld: the triangle mesh with per-face labels, object ids and materials, and the queries on it. */
#ifndef TERRABLD_MESH_H
#define TERRABLD_MESH_H

#include "common.h"
#include "context.h"

TBLD_BEGIN_DECLS

/** An immutable triangle mesh: double vertices, counter-clockwise triangles seen from the side the normal
 *  points to, a label, an object id and a material per face. Safe to read from several threads. \since 0.1 */
typedef struct tbld_mesh tbld_mesh;

/** Face labels (stored as uint8_t; values fixed forever). \since 0.1 */
enum {
  TBLD_LABEL_UNKNOWN = 0,
  TBLD_LABEL_TERRAIN = 1,
  TBLD_LABEL_WALL = 2,
  TBLD_LABEL_ROOF = 3,
  TBLD_LABEL_BASE = 4
};
/** Number of defined labels (one more than the largest). \since 0.1 */
#define TBLD_LABEL_COUNT 5
/** Room in per-label arrays of options (label_tol): labels 0 to 15, so that new labels leave the structs' sizes
 *  as they are. \since 0.1 */
#define TBLD_LABEL_SLOTS 16

/** Lower-case name of a label ("terrain", "wall", ...; "unknown" for undefined values). Static. \since 0.1 */
TBLD_API const char *tbld_label_name(int label);

/** Radio materials of faces (stored as uint8_t; values fixed forever): the ITU-R P.2040 materials that
 *  Sionna RT knows, under its names. TBLD_MATERIAL_NONE means "not given": such a face takes the default of
 *  its label (tbld_material_of_label) wherever a material is written. \since 0.1 */
enum {
  TBLD_MATERIAL_NONE = 0,
  TBLD_MATERIAL_CONCRETE = 1,
  TBLD_MATERIAL_BRICK = 2,
  TBLD_MATERIAL_PLASTERBOARD = 3,
  TBLD_MATERIAL_WOOD = 4,
  TBLD_MATERIAL_GLASS = 5,
  TBLD_MATERIAL_CEILING_BOARD = 6,
  TBLD_MATERIAL_CHIPBOARD = 7,
  TBLD_MATERIAL_PLYWOOD = 8,
  TBLD_MATERIAL_MARBLE = 9,
  TBLD_MATERIAL_FLOORBOARD = 10,
  TBLD_MATERIAL_METAL = 11,
  TBLD_MATERIAL_VERY_DRY_GROUND = 12,
  TBLD_MATERIAL_MEDIUM_DRY_GROUND = 13,
  TBLD_MATERIAL_WET_GROUND = 14
};
/** Number of defined materials (one more than the largest). \since 0.1 */
#define TBLD_MATERIAL_COUNT 15

/** The ITU name of a material ("concrete", "very_dry_ground", ...; "none" for TBLD_MATERIAL_NONE; NULL for
 *  undefined values). Static. \since 0.1 */
TBLD_API const char *tbld_material_name(int material);
/** The material of an ITU name (exact, lower case), or -1 for a name that is none of them. \since 0.1 */
TBLD_API int tbld_material_from_name(const char *name);
/** The material a face of this label takes when it has none: terrain medium_dry_ground, wall and base
 *  concrete, roof metal (as Sionna RT's own scenes), unknown concrete. \since 0.1 */
TBLD_API int tbld_material_of_label(int label);

/** Creates a mesh from arrays, all copied: xyz has 3*nverts doubles, tris 3*ntris indices, labels and
 *  objects ntris entries each or NULL (then TBLD_LABEL_UNKNOWN and -1). Fails with TBLD_EINVAL, naming the
 *  element, on an index out of range or a non-finite coordinate or one beyond 1e9 (no place on Earth). The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_new(tbld_context *ctx, const double *xyz, size_t nverts, const uint32_t *tris,
                           size_t ntris, const uint8_t *labels, const int32_t *objects, tbld_mesh **out);
/** Frees a mesh; NULL is ignored. \since 0.1 */
TBLD_API void tbld_mesh_free(tbld_mesh *mesh);

/** Number of vertices. \since 0.1 */
TBLD_API size_t tbld_mesh_num_vertices(tbld_context *ctx, const tbld_mesh *mesh);
/** Number of triangles. \since 0.1 */
TBLD_API size_t tbld_mesh_num_triangles(tbld_context *ctx, const tbld_mesh *mesh);
/** Borrowed view of the 3*nverts coordinates, valid until the mesh is freed (NULL when empty). \since 0.1 */
TBLD_API const double *tbld_mesh_vertices(tbld_context *ctx, const tbld_mesh *mesh);
/** Borrowed view of the 3*ntris vertex indices. \since 0.1 */
TBLD_API const uint32_t *tbld_mesh_triangles(tbld_context *ctx, const tbld_mesh *mesh);
/** Borrowed view of the ntris labels. \since 0.1 */
TBLD_API const uint8_t *tbld_mesh_labels(tbld_context *ctx, const tbld_mesh *mesh);
/** Borrowed view of the ntris object ids (-1: none, e.g. terrain). \since 0.1 */
TBLD_API const int32_t *tbld_mesh_objects(tbld_context *ctx, const tbld_mesh *mesh);

/** Borrowed view of the ntris materials (TBLD_MATERIAL_*; NONE where none was given). \since 0.1 */
TBLD_API const uint8_t *tbld_mesh_materials(tbld_context *ctx, const tbld_mesh *mesh);
/** A copy of mesh with the faces' materials replaced by materials[0..ntris) (NULL: all TBLD_MATERIAL_NONE).
 *  TBLD_EINVAL, naming the face, for a value of TBLD_MATERIAL_COUNT or more. The caller frees *out.
 *  \since 0.1 */
TBLD_API int tbld_mesh_with_materials(tbld_context *ctx, const tbld_mesh *mesh, const uint8_t *materials,
                                      tbld_mesh **out);
/** A copy of mesh with the faces' object ids replaced by objects[0..ntris) (NULL: all -1); an id below -1 is
 *  TBLD_EINVAL naming the face. The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_with_objects(tbld_context *ctx, const tbld_mesh *mesh, const int32_t *objects, tbld_mesh **out);

/** Flags of tbld_mesh_append(). \since 0.1 */
enum {
  TBLD_APPEND_WELD = 1 /**< merge vertices with exactly equal coordinates in the result */
};
/** A new mesh holding a's faces then b's (b's indices shifted); with TBLD_APPEND_WELD exactly coincident
 *  vertices are merged (first occurrence kept, faces that collapse are kept, as the checker must see them).
 *  b may be NULL (then only a, e.g. to weld it). The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_append(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, unsigned int flags,
                              tbld_mesh **out);
/** A new mesh with every vertex moved by (dx, dy, dz), e.g. to subtract a local origin. \since 0.1 */
TBLD_API int tbld_mesh_translate(tbld_context *ctx, const tbld_mesh *mesh, double dx, double dy, double dz,
                                 tbld_mesh **out);

/** Axis-aligned bounds {xmin, ymin, zmin, xmax, ymax, zmax} into out; TBLD_EINVAL for an empty mesh.
 *  \since 0.1 */
TBLD_API int tbld_mesh_bbox(tbld_context *ctx, const tbld_mesh *mesh, double out[6]);
/** Total surface area into *out. \since 0.1 */
TBLD_API int tbld_mesh_area(tbld_context *ctx, const tbld_mesh *mesh, double *out);
/** Area of each face into out (n >= ntris, else TBLD_EBUFS). \since 0.1 */
TBLD_API int tbld_mesh_face_areas(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n);
/** Unit normal of each face into out (3 per face; n >= 3*ntris). Degenerate faces get (0,0,0). \since 0.1 */
TBLD_API int tbld_mesh_face_normals(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n);
/** Angle-weighted unit normal of each vertex into out (3 per vertex; n >= 3*nverts); (0,0,0) for
 *  vertices in no face. \since 0.1 */
TBLD_API int tbld_mesh_vertex_normals(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n);

/** Face adjacency values for an edge with no neighbour / with more than one. \since 0.1 */
#define TBLD_ADJ_BORDER (-1)
#define TBLD_ADJ_NONMANIFOLD (-2)
/** For each face f and edge i (from corner i to corner i+1), the face across it into out[3*f+i]
 *  (n >= 3*ntris), or TBLD_ADJ_BORDER / TBLD_ADJ_NONMANIFOLD. \since 0.1 */
TBLD_API int tbld_mesh_face_adjacency(tbld_context *ctx, const tbld_mesh *mesh, int64_t *out, size_t n);

/** A list of index lists (compressed rows), returned by the queries below. Immutable. \since 0.1 */
typedef struct tbld_lists tbld_lists;
/** Frees a list set; NULL is ignored. \since 0.1 */
TBLD_API void tbld_lists_free(tbld_lists *lists);
/** Number of lists. \since 0.1 */
TBLD_API size_t tbld_lists_count(tbld_context *ctx, const tbld_lists *lists);
/** Length of list i (0 if i is out of range). \since 0.1 */
TBLD_API size_t tbld_lists_size(tbld_context *ctx, const tbld_lists *lists, size_t i);
/** Borrowed view of list i's items (NULL if i is out of range), valid until the set is freed. \since 0.1 */
TBLD_API const uint32_t *tbld_lists_items(tbld_context *ctx, const tbld_lists *lists, size_t i);

/** The ordered boundary loops: each list is the vertex sequence of one loop, following the faces'
 *  orientation (for a terrain seen from above: counter-clockwise outer border, clockwise holes). On a
 *  non-manifold boundary a walk may end where it cannot go on; such lists are open chains. \since 0.1 */
TBLD_API int tbld_mesh_boundary_loops(tbld_context *ctx, const tbld_mesh *mesh, tbld_lists **out);
/** The connected components through shared edges: each list holds the faces of one component, in
 *  increasing order; components are ordered by their smallest face. \since 0.1 */
TBLD_API int tbld_mesh_components(tbld_context *ctx, const tbld_mesh *mesh, tbld_lists **out);

/** One edge where two faces meet at an angle (a diffraction edge for a ray tracer). \since 0.1 */
typedef struct tbld_edge {
  uint32_t v[2];         /**< its vertices; face[0] runs from v[0] to v[1] */
  uint32_t face[2];      /**< the two faces */
  double p[2][3];        /**< the coordinates of v[0] and v[1] */
  double normal[2][3];   /**< the two faces' unit normals (pointing into the air) */
  uint8_t label[2];      /**< the two faces' labels */
  uint8_t material[2];   /**< the two faces' materials, as written (a label's default where a face has none) */
  double wedge_deg;      /**< the exterior wedge angle, the air's angle around the edge: 180 flat, 270 a convex
                              right-angled edge (a roof's eave), 90 a concave one (a wall's foot) */
} tbld_edge;

/** Options of tbld_mesh_edges(). \since 0.1 */
typedef struct tbld_edges_options {
  unsigned int version; /**< TBLD_EDGES_OPTIONS_VERSION */
  double min_turn_deg;  /**< an edge is kept when its wedge angle differs from 180 by more than this (default 10) */
  TBLD_ABI_TEST_FIELD
} tbld_edges_options;
#define TBLD_EDGES_OPTIONS_VERSION 1
#define TBLD_EDGES_OPTIONS_INIT {TBLD_EDGES_OPTIONS_VERSION, 10.0}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_edges_options_init(tbld_edges_options *opts, unsigned int version);

/** A list of edges, returned by tbld_mesh_edges(). Immutable. \since 0.1 */
typedef struct tbld_edges tbld_edges;
/** The diffraction edges of an oriented 2-manifold (with border): every edge shared by two faces whose
 *  wedge angle differs from flat by more than opts->min_turn_deg, in the order of their first face; border
 *  edges (the terrain's rim) are never edges. TBLD_ENONMANIFOLD naming the edge when one has more than two
 *  faces or two faces that disagree on its direction. opts may be NULL. The caller frees *out. \since 0.1 */
TBLD_API int tbld_mesh_edges(tbld_context *ctx, const tbld_mesh *mesh, const tbld_edges_options *opts,
                             tbld_edges **out);
/** Number of edges. \since 0.1 */
TBLD_API size_t tbld_edges_count(tbld_context *ctx, const tbld_edges *edges);
/** Borrowed view of the edges (NULL when there are none), valid until the list is freed. \since 0.1 */
TBLD_API const tbld_edge *tbld_edges_items(tbld_context *ctx, const tbld_edges *edges);
/** Frees an edge list; NULL is ignored. \since 0.1 */
TBLD_API void tbld_edges_free(tbld_edges *edges);

/** A spatial index over a mesh's faces for nearest-face queries (a bounding volume hierarchy). It
 *  borrows the mesh, which must outlive it. Immutable; safe to query from several threads. \since 0.1 */
typedef struct tbld_locator tbld_locator;
/** Builds a locator over a mesh with at least one face. The caller frees *out. \since 0.1 */
TBLD_API int tbld_locator_new(tbld_context *ctx, const tbld_mesh *mesh, tbld_locator **out);
/** Frees a locator; NULL is ignored. \since 0.1 */
TBLD_API void tbld_locator_free(tbld_locator *loc);
/** The face nearest to p (Euclidean), the closest point on it and the distance; any of the out pointers
 *  may be NULL. Ties go to the lowest face index. \since 0.1 */
TBLD_API int tbld_locator_nearest(tbld_context *ctx, const tbld_locator *loc, const double p[3],
                                  uint32_t *out_face, double out_point[3], double *out_dist);

TBLD_END_DECLS

#endif /* TERRABLD_MESH_H */
