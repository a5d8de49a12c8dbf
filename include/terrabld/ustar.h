/* libterrabld: U*, the orientation-selectable union of two shells (terrain + buildings as one shell). */
#ifndef TERRABLD_USTAR_H
#define TERRABLD_USTAR_H

#include "common.h"
#include "context.h"
#include "mesh.h"

TBLD_BEGIN_DECLS

/** Sides of a shell: the one its normals point to, and the other. \since 0.1 */
enum { TBLD_SIDE_NEG = -1, TBLD_SIDE_POS = 1 };

/** What tbld_ustar() kept. \since 0.1 */
typedef struct tbld_ustar_report {
  unsigned int version;          /**< TBLD_USTAR_REPORT_VERSION */
  size_t patches_a, kept_a;      /**< pieces of A between intersection curves, and those kept */
  size_t patches_b, kept_b;      /**< the same for B */
  size_t faces_a, faces_b;       /**< faces kept from A and from B */
  size_t b_untouched_kept;       /**< connected pieces of B meeting A nowhere, kept whole (floating) */
  size_t b_untouched_dropped;    /**< connected pieces of B meeting A nowhere, dropped whole (buried) */
  TBLD_ABI_TEST_FIELD
} tbld_ustar_report;
#define TBLD_USTAR_REPORT_VERSION 1
#define TBLD_USTAR_REPORT_INIT {TBLD_USTAR_REPORT_VERSION, 0, 0, 0, 0, 0, 0, 0, 0}
/** Sets *s to TBLD_USTAR_REPORT_INIT for version (1 <= version <= TBLD_USTAR_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_ustar_report_init(tbld_ustar_report *s, unsigned int version);

/** U*: both inputs are checked first (a self-intersecting one is TBLD_ESELFINTERSECT naming two faces and
 *  their objects, a non-manifold or inconsistently oriented one TBLD_ENONMANIFOLD). Keeps the part of A on side keep_a of B and the part of B on side keep_b of A (TBLD_SIDE_*). A and
 *  B are oriented 2-manifolds without self-intersections (open or closed, any number of components);
 *  they are corefined (CGAL), cut into patches along the intersection curves, each patch classified by
 *  one interior point against the other shell (sign against the nearest point's angle-weighted
 *  pseudo-normal, so open shells work), and the kept patches stitched at the shared intersection
 *  vertices. Where the shells coincide (coplanar faces) one copy at most is kept, A's: for a union or an
 *  intersection (keep_a == keep_b) where the two are oriented alike, for a difference where they are
 *  opposite; B's never. So a building standing exactly on flat ground leaves no terrain under it. Where B
 *  reaches past the border of an open A (a building over the DEM's edge), a vertical skirt along that
 *  border cuts B, and B's pieces beyond it are dropped: the joined terrain keeps its borders, which then
 *  run over the cut buildings. When keep_a and keep_b differ, the piece kept on its negative side is
 *  turned over so the result is consistently oriented. Labels and object ids come from the faces the pieces were cut
 *  from. Terrain + buildings: A = terrain, B = solids, keep_a = keep_b = TBLD_SIDE_POS. report may be
 *  NULL. The caller frees *out. \since 0.1 */
TBLD_API int tbld_ustar(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int keep_a, int keep_b,
                        tbld_mesh **out, tbld_ustar_report *report);

/** Options of tbld_solids_union(). \since 0.1 */
typedef struct tbld_union_options {
  unsigned int version; /**< TBLD_UNION_OPTIONS_VERSION */
  int skip_invalid;     /**< 1: leave out (with a warning naming each) solids that are open, non-manifold or
                             self-intersecting; 0: refuse them (TBLD_ENONMANIFOLD), the default */
  double touch_gap;     /**< where two solids touch along an edge or at a corner only, each gets its own
                             copy of the vertices there, moved this far into it (0.001: 1 mm) */
  double repair_alpha;  /**< a solid unfit for the union (self-intersecting, open, not a 2-manifold) is replaced
                             by its 3D alpha wrap: a closed 2-manifold that enters no gap or cavity narrower
                             than this (m; 3.0); 0: no repair. \since 0.1 */
  double repair_offset; /**< the wrap lies this far outside the solid's faces (m; 0.05). \since 0.1 */
  const char *const *object_names; /**< object id i's name (a building's file or id), used by the warnings and
                                        errors that name a solid; NULL (default): they give the object id */
  size_t num_object_names;         /**< entries of object_names */
  TBLD_ABI_TEST_FIELD
} tbld_union_options;
#define TBLD_UNION_OPTIONS_VERSION 1
#define TBLD_UNION_OPTIONS_INIT {TBLD_UNION_OPTIONS_VERSION, 0, 0.001, 3.0, 0.05, NULL, 0}
/** Sets *s to TBLD_UNION_OPTIONS_INIT for version (1 <= version <= TBLD_UNION_OPTIONS_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_union_options_init(tbld_union_options *s, unsigned int version);

/** What tbld_solids_union() did. \since 0.1 */
typedef struct tbld_union_report {
  unsigned int version; /**< TBLD_UNION_REPORT_VERSION */
  size_t solids;        /**< connected pieces of the input */
  size_t left_out;      /**< of them, unfit and left out (skip_invalid) */
  size_t groups;        /**< groups of two or more solids whose boxes overlap, each joined by U* */
  size_t joined;        /**< solids in those groups */
  size_t pieces;        /**< connected pieces of the union */
  size_t separated;     /**< vertex copies made where solids touch along an edge or at a corner only */
  size_t not_joined;    /**< solids of the groups left out because their join was not valid */
  size_t grown;         /**< solids joined only once grown by touch_gap (walls nearly coinciding) */
  size_t repaired;      /**< unfit solids replaced by their alpha wrap (repair_alpha) \since 0.1 */
  TBLD_ABI_TEST_FIELD
} tbld_union_report;
#define TBLD_UNION_REPORT_VERSION 1
#define TBLD_UNION_REPORT_INIT {TBLD_UNION_REPORT_VERSION, 0, 0, 0, 0, 0, 0, 0, 0, 0}
/** Sets *s to TBLD_UNION_REPORT_INIT for version (1 <= version <= TBLD_UNION_REPORT_VERSION; TBLD_EINVAL else).
 *  \since 0.1 */
TBLD_API int tbld_union_report_init(tbld_union_report *s, unsigned int version);

/** The union of closed solids that may overlap or share walls (third-party building meshes, each made a
 *  solid by tbld_solid_from_mesh(), appended): each connected piece of solids is a solid; those whose boxes
 *  overlap are joined by tbld_ustar() with both outsides kept, one at a time along x, each join checked near
 *  its cut and each group's union in full (a solid whose join is not valid, as where walls nearly coincide, is tried again grown by touch_gap along
 *  its vertex normals, so that its walls clearly overlap its neighbours', then left out with a warning),
 *  group by group on the context's threads; walls two solids share face to face vanish, faces they share side by side keep one copy.
 *  Labels and object ids survive. The result is the B of terrain + buildings. Where two solids touch along
 *  an edge or at a corner only (the union is not a 2-manifold there), each keeps its own copy of those
 *  vertices, moved touch_gap into it. opts and report may be NULL. The caller frees *out. \since 0.1 */
TBLD_API int tbld_solids_union(tbld_context *ctx, const tbld_mesh *solids, const tbld_union_options *opts,
                               tbld_mesh **out, tbld_union_report *report);

TBLD_END_DECLS

#endif /* TERRABLD_USTAR_H */
