/* libterrabld: simplification of a shell: best-fit planes (PCA), clusters of near-coplanar faces as flat polygons. */
#ifndef TERRABLD_SIMPLIFY_H
#define TERRABLD_SIMPLIFY_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** The best-fit plane of a set of faces. \since 0.1 */
typedef struct tbld_plane {
  double point[3];  /**< the area-weighted centroid of the faces, on the plane */
  double normal[3]; /**< unit normal, on the side of the faces' mean normal */
  double rms;       /**< root mean square distance of the faces (area-weighted, exact over each face) to it */
  double max_dist;  /**< the largest distance of a face corner to it */
  double area;      /**< the faces' total area */
  double spread[3]; /**< the covariance's eigenvalues, smallest first (m^2); spread[0] is rms^2, measured */
} tbld_plane;

/** Fits a plane to faces faces[0..n) of mesh (faces NULL: all of them) by principal component analysis: the
 *  area-weighted covariance of the faces (integrated exactly over each triangle, coordinates taken relative
 *  to the centroid first so UTM-size offsets lose nothing), its 3x3 symmetric eigen-decomposition (cyclic
 *  Jacobi), the normal along the smallest eigenvalue. TBLD_EDEGENERATE when the faces have no area or lie
 *  along one line (no plane is defined); TBLD_EINVAL for an index out of range. \since 0.1 */
TBLD_API int tbld_mesh_fit_plane(tbld_context *ctx, const tbld_mesh *mesh, const uint32_t *faces, size_t n,
                                 tbld_plane *out);

/** Options of tbld_mesh_cluster(). \since 0.1 */
typedef struct tbld_cluster_options {
  unsigned int version; /**< TBLD_CLUSTER_OPTIONS_VERSION */
  double angle_tol;     /**< degrees: a face joins when its normal is within this of the cluster's plane (2) */
  double dist_tol;      /**< metres: the deviation allowed (0.1): corners within half of it of the plane, and
                             the contour chains simplified within the other half */
  int by_object;        /**< 1: faces of different object ids never share a cluster (the default) */
  double label_tol[TBLD_LABEL_SLOTS]; /**< indexed by label (TBLD_LABEL_*): > 0, dist_tol for the faces of that
                                           label, say 1 m for terrain from a 25 m DEM and 0.05 m for walls and
                                           roofs; 0: dist_tol */
  int terrain_tin;      /**< 1 (the default): each connected region of terrain faces that all face up (a height
                             field) is one polygon, re-triangulated as a greedy TIN within half its tolerance
                             vertically (far fewer faces than planes on a DEM); 0: terrain clustered in planes */
  TBLD_ABI_TEST_FIELD
} tbld_cluster_options;
#define TBLD_CLUSTER_OPTIONS_VERSION 1
#define TBLD_CLUSTER_OPTIONS_INIT {TBLD_CLUSTER_OPTIONS_VERSION, 2.0, 0.1, 1, {0}, 1}
/** Sets *s to TBLD_CLUSTER_OPTIONS_INIT for version (1 <= version <= TBLD_CLUSTER_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_cluster_options_init(tbld_cluster_options *s, unsigned int version);

/** Flat polygons with holes: the clusters of a mesh. Immutable; free with tbld_polyset_free(). \since 0.1 */
typedef struct tbld_polyset tbld_polyset;

/** One polygon of a polyset. \since 0.1 */
typedef struct tbld_polygon_info {
  tbld_plane plane;  /**< its plane (rms, max_dist and area measured over its faces) */
  uint8_t label;     /**< TBLD_LABEL_* of its faces */
  int32_t object;    /**< object id of its faces (that of its first face when by_object is 0) */
  size_t faces;      /**< faces of the mesh it covers */
  size_t contours;   /**< its outer contour (counter-clockwise about the normal) and holes (clockwise) */
  int heightfield;   /**< 1: a terrain height field (plane horizontal), re-triangulated as a TIN in plan */
  uint8_t material;  /**< TBLD_MATERIAL_* of its faces (faces of different materials never share a polygon) */
} tbld_polygon_info;

/** Clusters the faces of an oriented 2-manifold by region growing over edge-adjacent faces of the same label
 *  (and object id): a face joins when its normal is within angle_tol of the cluster's plane and its corners
 *  within dist_tol / 2 of it, the plane refitted by PCA as the cluster grows and every face checked against the
 *  final plane (a face that strays is left to a later cluster), so each polygon's faces lie within dist_tol / 2
 *  of its plane. Each polygon's contours are the borders of its faces, as vertex ids of mesh, so neighbours'
 *  contours share vertices exactly. Each polygon's tolerance is that of its label (label_tol, else dist_tol). A
 *  non-manifold edge is refused (TBLD_ENONMANIFOLD, naming it); bad tolerances are TBLD_EINVAL. opts may be NULL. \since 0.1 */
TBLD_API int tbld_mesh_cluster(tbld_context *ctx, const tbld_mesh *mesh, const tbld_cluster_options *opts,
                               tbld_polyset **out);
/** Frees a polyset; NULL is ignored. \since 0.1 */
TBLD_API void tbld_polyset_free(tbld_polyset *ps);
/** Polygons in the set. \since 0.1 */
TBLD_API size_t tbld_polyset_count(tbld_context *ctx, const tbld_polyset *ps);
/** Contours of all polygons (outer ones and holes), the paper's second count. \since 0.1 */
TBLD_API size_t tbld_polyset_num_contours(tbld_context *ctx, const tbld_polyset *ps);
/** Polygon i. TBLD_EINVAL when out of range. \since 0.1 */
TBLD_API int tbld_polyset_polygon(tbld_context *ctx, const tbld_polyset *ps, size_t i, tbld_polygon_info *out);
/** The faces of the mesh polygon i covers (*n of them); NULL when i is out of range. \since 0.1 */
TBLD_API const uint32_t *tbld_polyset_faces(tbld_context *ctx, const tbld_polyset *ps, size_t i, size_t *n);
/** Contour k of polygon i (0: the outer one, then the holes) as *n vertex ids of the mesh, in order, not
 *  repeating the first; NULL when i or k is out of range. \since 0.1 */
TBLD_API const uint32_t *tbld_polyset_contour(tbld_context *ctx, const tbld_polyset *ps, size_t i, size_t k,
                                              size_t *n);

/** Options of tbld_polyset_triangulate(): the quality of the new faces. \since 0.1 */
typedef struct tbld_triangulate_options {
  unsigned int version; /**< TBLD_TRIANGULATE_OPTIONS_VERSION */
  double min_angle;     /**< degrees: Delaunay refinement until every new angle is at least this, where the
                             input's own angles allow (default 1, so that no face is a needle a ray tracer's float
                             tests miss; 0: none; up to about 30, 20.7 always terminates). A terrain TIN is refined
                             for its angles in plan and, where its plan angles are below 20 degrees, for 1 degree
                             in 3D (a steep slope) */
  double max_area;      /**< m^2: largest new face (terrain: in plan); 0: no limit */
  double max_edge;      /**< m: longest new edge (terrain: in plan); 0: no limit */
  int keep_border;      /**< 1: no point is added on the mesh's open border, which stays as it is, vertex for vertex
                             (a tile's seams, which its neighbour must match); 0 (default): a border edge may be split
                             for the angles of the faces beside it \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_triangulate_options;
#define TBLD_TRIANGULATE_OPTIONS_VERSION 1
#define TBLD_TRIANGULATE_OPTIONS_INIT {TBLD_TRIANGULATE_OPTIONS_VERSION, 1.0, 0, 0, 0}
/** Sets *s to TBLD_TRIANGULATE_OPTIONS_INIT for version (1 <= version <= TBLD_TRIANGULATE_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_triangulate_options_init(tbld_triangulate_options *s, unsigned int version);

/** What a simplification did and measured. \since 0.1 */
typedef struct tbld_simplify_report {
  unsigned int version; /**< TBLD_SIMPLIFY_REPORT_VERSION: set by the caller (TBLD_SIMPLIFY_REPORT_INIT) */
  size_t faces_in, faces_out;
  size_t polygons, contours; /**< the paper's two counts */
  size_t heightfields;       /**< polygons re-triangulated as terrain TINs */
  size_t kept;               /**< polygons that kept their own faces (pinched, contours crossing in their plane,
                                  new faces crossing others) */
  size_t steiner;            /**< points the quality refinement added (on shared chains: once for both sides) */
  double min_angle;          /**< degrees: the smallest angle of a new face (in its plane; terrain: in plan) */
  size_t below_min_angle;    /**< new faces with an angle below min_angle: where an input angle is smaller, or
                                  a refinement stopped at its budget (see capped) */
  size_t capped;             /**< polygons whose refinement stopped at its point budget */
  double tin_max_err;        /**< terrain TINs: the largest vertical distance to the input left (measured at
                                  the input's vertices and where its edges cross the TIN's) */
  double seconds_cluster, seconds_triangulate;
  size_t slivers;            /**< new faces with an angle below TBLD_SLIVER_DEG (1 degree, in 3D) that the input
                                  does not force: what the refinement and a TIN's sliver passes left (a few on
                                  cliffs and terraces, beside a wall's foot) \since 0.1 */
  size_t slivers_forced;     /**< faces below TBLD_SLIVER_DEG that the input forces: that corner lies between two
                                  of the polygon's contour edges, or the face spans a part of its polygon narrower
                                  than the polygon's tolerance (a footprint or a gap a few millimetres wide), or
                                  it is one of the faces a polygon kept \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_simplify_report;
#define TBLD_SIMPLIFY_REPORT_VERSION 1
#define TBLD_SIMPLIFY_REPORT_INIT {TBLD_SIMPLIFY_REPORT_VERSION, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}
/** Sets *s to TBLD_SIMPLIFY_REPORT_INIT for version (1 <= version <= TBLD_SIMPLIFY_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_simplify_report_init(tbld_simplify_report *s, unsigned int version);

/** Rebuilds mesh from the polyset clustered from it: the contours cut into chains between corners (vertices
 *  met by three or more polygons, or twice by one; the mesh border stays whole), each chain simplified once
 *  by Douglas-Peucker within half the smaller tolerance of the two polygons it separates, then each polygon
 *  triangulated in its plane by a constrained Delaunay triangulation (CGAL) of what stays of its contours, at
 *  the vertices' own positions, so neighbours still share every vertex (no crack, no T-junction); each new
 *  face takes its polygon's label and object. The old and the new surface both lie within half its tolerance
 *  of each plane. A height field polygon (terrain) is a greedy TIN in plan: its inner vertices are inserted,
 *  worst first, until the TIN is within half its tolerance of the input vertically, checked at the input's
 *  vertices and wherever an input edge crosses a TIN edge (so everywhere, the two surfaces being linear
 *  between those points). With opts->min_angle, max_area or max_edge each polygon is then refined by CGAL's
 *  Delaunay mesher: inner points on its plane (on the TIN), points on a shared chain added to both sides
 *  (the neighbour is re-meshed with them until no side adds more). A polygon pinched at a vertex (met twice
 *  by its contours), whose contours cross in its plane, or whose new faces would cross other faces (two
 *  buildings millimetres apart) keeps its own faces; the result is checked for that. opts and report may be NULL.
 *  TBLD_EINVAL when ps was not clustered from a mesh of this size or for bad options. \since 0.1 */
TBLD_API int tbld_polyset_triangulate(tbld_context *ctx, const tbld_polyset *ps, const tbld_mesh *mesh,
                                      const tbld_triangulate_options *opts, tbld_mesh **out,
                                      tbld_simplify_report *report);

/** Options of tbld_mesh_simplify(). \since 0.1 */
typedef struct tbld_simplify_options {
  unsigned int version;                     /**< TBLD_SIMPLIFY_OPTIONS_VERSION */
  const tbld_cluster_options *cluster;     /**< the clustering; NULL: TBLD_CLUSTER_OPTIONS_INIT (borrowed for the
                                                call) */
  const tbld_triangulate_options *quality; /**< the triangulation; NULL: TBLD_TRIANGULATE_OPTIONS_INIT (borrowed) */
  TBLD_ABI_TEST_FIELD
} tbld_simplify_options;
#define TBLD_SIMPLIFY_OPTIONS_VERSION 1
#define TBLD_SIMPLIFY_OPTIONS_INIT {TBLD_SIMPLIFY_OPTIONS_VERSION, NULL, NULL}
/** Sets *s to TBLD_SIMPLIFY_OPTIONS_INIT for version (1 <= version <= TBLD_SIMPLIFY_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_simplify_options_init(tbld_simplify_options *s, unsigned int version);

/** Simplifies an oriented 2-manifold: tbld_mesh_cluster() then tbld_polyset_triangulate() (by default
 *  dist_tol 0.1 m, 2 degrees, terrain as TINs, refined to 1 degree: no needle the input does not force, for
 *  about 1 % more faces; set quality.min_angle to 0 for the fewest faces, or to 20 for well-shaped ones, at a
 *  cost in faces where walls are thin). The result has the same border
 *  loops and components, every face the label and object of the faces it replaces, and lies within dist_tol
 *  (per label) of the input both ways. opts and report may be NULL. \since 0.1 */
TBLD_API int tbld_mesh_simplify(tbld_context *ctx, const tbld_mesh *mesh, const tbld_simplify_options *opts,
                                tbld_mesh **out, tbld_simplify_report *report);

TBLD_END_DECLS

#endif /* TERRABLD_SIMPLIFY_H */
