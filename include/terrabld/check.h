/* libterrabld: the mesh validity report (topology, self-intersections, quality, measures) and its JSON. */
#ifndef TERRABLD_CHECK_H
#define TERRABLD_CHECK_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** Options of tbld_mesh_check(). Initialise with TBLD_CHECK_OPTIONS_INIT or tbld_check_options_init().
 *  \since 0.1 */
typedef struct tbld_check_options {
  unsigned int version;       /**< TBLD_CHECK_OPTIONS_VERSION */
  int self_intersections;     /**< 1 (default): run the exact self-intersection test; 0: skip it */
  uint64_t max_intersections; /**< stop counting intersecting pairs past this (0: no limit; default 1e6) */
  TBLD_ABI_TEST_FIELD
} tbld_check_options;
#define TBLD_CHECK_OPTIONS_VERSION 1
#define TBLD_CHECK_OPTIONS_INIT {TBLD_CHECK_OPTIONS_VERSION, 1, 1000000u}
/** Fills opts with the defaults of the given version; TBLD_EINVAL for an unknown version. \since 0.1 */
TBLD_API int tbld_check_options_init(tbld_check_options *opts, unsigned int version);

/** Value of the example fields when there is no such defect. \since 0.1 */
#define TBLD_NONE UINT32_MAX

/** What tbld_mesh_check() found. The caller owns the struct; set version (TBLD_CHECK_REPORT_INIT) and
 *  the library fills the fields of that version. Examples name the first defect of each kind found
 *  (vertex or face indices, TBLD_NONE when there is none). \since 0.1 */
typedef struct tbld_check_report {
  unsigned int version;            /**< TBLD_CHECK_REPORT_VERSION */
  uint64_t vertices;               /**< vertex count */
  uint64_t triangles;              /**< face count */
  uint64_t edges;                  /**< undirected edges */
  uint64_t unreferenced_vertices;  /**< vertices in no face (not a defect) */
  uint64_t boundary_edges;         /**< edges with one face */
  uint64_t boundary_loops;         /**< closed or open boundary walks */
  uint64_t nonmanifold_edges;      /**< edges with more than two faces */
  uint64_t nonmanifold_vertices;   /**< vertices whose faces form more than one fan (bow-ties) */
  uint64_t inconsistent_edges;     /**< two-face edges traversed the same way by both (a flipped face) */
  uint64_t degenerate_faces;       /**< repeated index or exactly collinear corners */
  uint64_t duplicate_faces;        /**< extra copies of a face on the same three vertices */
  uint64_t self_intersections;     /**< pairs of faces meeting other than in shared vertices/edges */
  int self_intersections_checked;  /**< 0 if the test was skipped, 1 if run, 2 if stopped at the limit */
  uint64_t tjunctions;             /**< boundary vertices lying inside another boundary edge (cracks) */
  uint64_t components;             /**< connected components through edges */
  double min_angle_deg;            /**< smallest corner angle over non-degenerate faces (0 if none) */
  double median_angle_deg;         /**< median corner angle */
  double area;                     /**< total area */
  double signed_volume;            /**< enclosed volume, positive for outward normals (closed meshes) */
  double bbox[6];                  /**< xmin ymin zmin xmax ymax zmax (zeros when empty) */
  int valid;                       /**< 1: 2-manifold, consistently oriented, no degenerate, duplicate or
                                        intersecting faces, no T-junctions (may be open) */
  int closed;                      /**< 1: valid and without boundary edges */
  int single_border;               /**< 1: valid with exactly one boundary loop (a terrain without voids) */
  uint32_t ex_nonmanifold_edge[2]; /**< example: the two vertices of a non-manifold edge */
  uint32_t ex_nonmanifold_vertex;  /**< example: a bow-tie vertex */
  uint32_t ex_inconsistent_edge[2];/**< example: an inconsistently oriented edge */
  uint32_t ex_degenerate_face;     /**< example: a degenerate face */
  uint32_t ex_duplicate_face[2];   /**< example: a face and its copy */
  uint32_t ex_intersection[2];     /**< example: two intersecting faces */
  uint32_t ex_tjunction[3];        /**< example: vertex, and the edge (two vertices) it lies on */
  uint64_t slivers;                /**< non-degenerate faces with a corner below TBLD_SLIVER_DEG (not a defect:
                                        where a ray tracer's float arithmetic misses) \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_check_report;
/** The corner angle (degrees) below which a face counts as a sliver in tbld_check_report. \since 0.1 */
#define TBLD_SLIVER_DEG 1.0
#define TBLD_CHECK_REPORT_VERSION 1
#define TBLD_CHECK_REPORT_INIT {TBLD_CHECK_REPORT_VERSION, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, \
  0.0, 0.0, 0.0, 0.0, {0.0, 0.0, 0.0, 0.0, 0.0, 0.0}, 0, 0, 0, {0, 0}, 0, {0, 0}, 0, {0, 0}, {0, 0}, {0, 0, 0}, 0}
/** Sets *s to TBLD_CHECK_REPORT_INIT for version (1 <= version <= TBLD_CHECK_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_check_report_init(tbld_check_report *s, unsigned int version);

/** Checks a mesh and fills *report (whose version field must be set). opts may be NULL (defaults).
 *  Reports progress; TBLD_ECANCELED if the callback asks to stop. \since 0.1 */
TBLD_API int tbld_mesh_check(tbld_context *ctx, const tbld_mesh *mesh, const tbld_check_options *opts,
                             tbld_check_report *report);
/** Renders a report as one JSON object (with a "defects" list naming each kind found and an example);
 *  the caller frees *out with tbld_free(). \since 0.1 */
TBLD_API int tbld_check_report_json(tbld_context *ctx, const tbld_check_report *report, char **out);

TBLD_END_DECLS

#endif /* TERRABLD_CHECK_H */
