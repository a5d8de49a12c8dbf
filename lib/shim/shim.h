/* The C entry points of the C++17 shim (CGAL/OpenMesh); every body runs behind the exception firewall. */
#ifndef TBLD_SHIM_H
#define TBLD_SHIM_H

#include "terrabld.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Exact degeneracy of every face (repeated index or collinear corners): deg[f] = 1 if degenerate. */
int tbld_shim_degenerate_faces(tbld_context *ctx, const double *xyz, const uint32_t *tri, size_t nt,
                               uint8_t *deg);

/* Result of the exact self-intersection test (tbld__self_intersections). */
typedef struct {
  uint64_t pairs;     /* intersecting face pairs found */
  int stopped;        /* 1 if counting stopped at max_pairs */
  uint32_t first[2];  /* the first pair found (UINT32_MAX if none) */
} tbld_shim_si;

/* For each of the n face pairs (two indices each), whether the two faces meet other than in the vertices or the
 * edge they share (exact predicates): meet[k] = 1. Both faces non-degenerate. The narrow phase of
 * tbld__self_intersections (core/selfint.h). */
int tbld_shim_faces_meet(tbld_context *ctx, const double *xyz, const uint32_t *tri, const uint32_t *pairs, size_t n,
                         uint8_t *meet);

/* Counts boundary vertices lying strictly inside a boundary edge they are not an end of (T-junctions).
 * bedges holds 2 vertex indices per edge; example: vertex, edge start, edge end. */
int tbld_shim_tjunctions(tbld_context *ctx, const double *xyz, const uint32_t *bverts, size_t nbv,
                         const uint32_t *bedges, size_t nbe, uint64_t *count, uint32_t example[3]);

/* The first pair of footprint ring segments that cross, overlap or touch (other than consecutive segments
 * at their shared corner): rings and segment indices within them, and a point where they meet. */
typedef struct {
  int found;
  size_t ring[2], seg[2];
  double where[2];
} tbld_shim_crossing;
int tbld_shim_rings_cross(tbld_context *ctx, const double *xy, const size_t *sizes, size_t nrings,
                          tbld_shim_crossing *out);

/* Constrained Delaunay triangulation of a polygon with holes (rings as in tbld_footprints_add, already
 * valid): *tris gets CCW triangles over the ring points (numbered across the rings), malloc'd. */
int tbld_shim_polygon_cdt(tbld_context *ctx, const double *xy, const size_t *sizes, size_t nrings, uint32_t **tris,
                          size_t *ntris);

/* One polygon of a polyset, meshed in its plane (planar) or in plan (a height field), refined with inner
 * points only: a face that stays below min_angle for want of a point on a ring edge asks for it (split). Points: the rings
 * first (sizes[r] each, outer then holes, as constraints), then ncand candidates (height field: inserted
 * greedily until the TIN is within tol of the input surface vertically, at the points and where input
 * edges cross the TIN's edges), then points only the input faces use. */
typedef struct {
  size_t npts, nrings, ncand, nin;
  const double *xy;       /* 2 per point */
  const double *z;        /* height field: 1 per point; NULL: planar */
  const size_t *sizes;
  const uint32_t *in_tris; /* height field: nin input faces over the points */
  double tol;             /* height field: vertical error allowed */
  double min_angle;       /* degrees, 0: no quality refinement */
  double max_edge, max_area; /* 0: none */
  size_t max_steiner;     /* refinement stops after this many points */
  int split_requests;     /* 1: ask for ring edges to split where a face stays below min_angle */
  double split_floor;     /* a face narrower than this (its smallest altitude) asks for no split */
  int keep_requests;      /* height field: 1 to ask for dropped contour points the TIN needs (keep), not insert them */
} tbld_shim_pmesh_in;
typedef struct {
  uint32_t *tri;   /* 3 per triangle (counter-clockwise), point indices; >= npts: new points */
  size_t ntri, nnew;
  double *new_xyz; /* 3 per new point (all inside): x, y and (height field) z on the TIN */
  uint32_t *split; /* 2 per ring edge to split (its ring points), to lift a face above min_angle */
  size_t nsplit;
  double min_angle; /* degrees, smallest angle of the result */
  size_t below;    /* triangles with an angle below min_angle */
  size_t inserted; /* height field: candidates inserted */
  double max_err;  /* height field: the largest vertical error left (measured) */
  int capped;      /* refinement stopped at max_steiner */
  size_t slivers, slivers_forced; /* triangles with an angle below 1 degree in 3D: not forced by the input, forced */
  uint32_t *keep;  /* height field: nkeep dropped contour points the TIN needs on their chains */
  size_t nkeep;
  uint32_t *cross; /* rings that cross or touch in the plane: ncross ring edges involved (their first points) */
  size_t ncross;
} tbld_shim_pmesh_out;
/* Meshes one polygon (see above); the out arrays are malloc'd, free with tbld_shim_pmesh_free (also after a
 * failure). Rings that cross or touch other than at their points are TBLD_EDEGENERATE, with cross filled. */
int tbld_shim_polygon_mesh(tbld_context *ctx, const tbld_shim_pmesh_in *in, tbld_shim_pmesh_out *out);
void tbld_shim_pmesh_free(tbld_shim_pmesh_out *out);

/* An exact planar arrangement of tagged segments (CGAL Arrangement_2): rings are added, then the arrangement
 * of all of them is built and read back as a DCEL, numbered in CGAL's own orders. Edge e is halfedges 2e and
 * 2e + 1 (twins: h ^ 1; the source of h is the target of its twin); a halfedge has its face on its left. */
typedef struct tbld_shim_arr tbld_shim_arr;
typedef struct {
  size_t nv, ne, nf, unbounded; /* unbounded: the index of the unbounded face */
  double *xy;                   /* per vertex: its point, rounded to doubles */
  size_t *vhalf_off;            /* vertex v: the halfedges ending at it, vhalf[vhalf_off[v] .. vhalf_off[v+1]), */
  uint32_t *vhalf;              /* clockwise around it (CGAL's incident_halfedges) */
  uint32_t *htarget, *hnext, *hface; /* per halfedge: where it ends, the next one around its face, its face */
  size_t *tag_off;              /* edge e: the tags of the rings it lies on, tags[tag_off[e] .. tag_off[e+1]) */
  int32_t *tags;
  uint32_t *fouter;             /* per face: a halfedge of its outer boundary (UINT32_MAX: the unbounded face) */
  size_t *finner_off;           /* face f: one halfedge per hole, finner[finner_off[f] .. finner_off[f+1]) */
  uint32_t *finner;
} tbld_shim_dcel;
/* A ring point: (x, y) when from < 0; else the point at t along vertex from -> vertex to of the arrangement
 * last built (exact; rounded to doubles when that stays on the segment). */
typedef struct {
  double x, y;
  int32_t from, to;
  double t;
} tbld_shim_arr_point;
tbld_shim_arr *tbld_shim_arr_new(void); /* NULL: out of memory */
void tbld_shim_arr_free(tbld_shim_arr *a);
/* Adds the n segments p[i] -> p[(i + 1) % n], tagged with tag, for the next build. */
int tbld_shim_arr_add_ring(tbld_context *ctx, tbld_shim_arr *a, size_t n, const tbld_shim_arr_point *p, int32_t tag);
/* (Re)builds the arrangement of every segment added so far; out's arrays are malloc'd (tbld_shim_dcel_free,
 * also after a failure). */
int tbld_shim_arr_build(tbld_context *ctx, tbld_shim_arr *a, tbld_shim_dcel *out);
void tbld_shim_dcel_free(tbld_shim_dcel *d);
/* The exact constrained Delaunay triangulation of a bounded face of the last build (its outer boundary and
 * holes): *ntri CCW triangles as vertex indices in *tri (malloc'd). */
int tbld_shim_arr_face_cdt(tbld_context *ctx, const tbld_shim_arr *a, uint32_t face, uint32_t **tri, size_t *ntri);

/* One corefined mesh: vertices, faces with the index of the input face each came from, and the
 * intersection edges (vertex pairs). */
typedef struct {
  size_t nv, nt, ncut;
  double *xyz;
  uint32_t *tri, *origin, *cut;
} tbld_shim_corefined;
/* Corefines a with b into out[0] (from a) and out[1] (from b); both must be oriented 2-manifolds without
 * self-intersections (TBLD_ESELFINTERSECT / TBLD_ENONMANIFOLD otherwise). Free each with
 * tbld_shim_corefined_free, also after a failure. */
int tbld_shim_corefine(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, tbld_shim_corefined out[2]);
void tbld_shim_corefined_free(tbld_shim_corefined *c);

/* The constrained Delaunay triangulation of contours (lib/shim/contour_cdt.cpp), built in three steps:
 * begin takes npts points (xy, borrowed until finish) in CGAL's spatial-sort order, cut in two; the two parts
 * (0: sort the first and insert it, 1: sort the rest) may run on two threads at once; finish inserts the rest
 * and the nseg segments (point index pairs) as constraints. kept[i] (npts) is the index of the point kept for
 * point i (an earlier equal point, or i). Constraints that cross are TBLD_ESELFINTERSECT. The same points give
 * the same triangulation however the parts run. */
typedef struct tbld_shim_cdt tbld_shim_cdt;
int tbld_shim_cdt_begin(tbld_context *ctx, const double *xy, size_t npts, tbld_shim_cdt **out);
int tbld_shim_cdt_part(tbld_context *ctx, tbld_shim_cdt *t, int part, uint32_t *kept);
int tbld_shim_cdt_finish(tbld_context *ctx, tbld_shim_cdt *t, const uint32_t *seg, size_t nseg, uint32_t *kept);
/* The finite faces: corners (counter-clockwise), the face across the edge opposite each corner (-1: none), and
 * a bit per corner k set when that edge is a constraint. Free with tbld_shim_cdt_faces_free. */
typedef struct {
  uint32_t *tri;
  int64_t *nbr;
  uint8_t *cons;
  size_t nt;
} tbld_shim_cdt_faces_out;
int tbld_shim_cdt_faces(tbld_context *ctx, tbld_shim_cdt *t, tbld_shim_cdt_faces_out *out);
void tbld_shim_cdt_faces_free(tbld_shim_cdt_faces_out *o);
void tbld_shim_cdt_free(tbld_shim_cdt *t);
/* The first pair of segments (exact test) that meet other than at one shared end point: found[0] < found[1]
 * (both (size_t)-1 if none) and a point where they meet. */
int tbld_shim_segments_cross(tbld_context *ctx, const double *xy, const uint32_t *seg, size_t nseg, size_t found[2],
                             double where[2]);

/* A 3D alpha wrap of mesh in (any faces: self-intersecting, open): *xyz and *tri (malloc'd, also to free after a
 * failure) get a closed oriented 2-manifold without self-intersections, about offset outside the faces; alpha
 * bounds the gaps and cavities the wrap does not enter. simplify_dist > 0: then simplified by edge collapses
 * that stay within simplify_dist of in's faces and turn no face over (the result is to be checked again).
 * (lib/shim/wrap.cpp) */
int tbld_shim_alpha_wrap(tbld_context *ctx, const tbld_mesh *in, double alpha, double offset, double simplify_dist,
                         double **xyz, size_t *nv, uint32_t **tri, size_t *nt);

/* Exact 2D predicates (lib/shim/predicates.cpp): the sign of the orientation of a, b, c (+1 counter-clockwise,
 * 0 collinear, -1 clockwise), and whether p is strictly inside the circle through a, b, c (counter-clockwise). */
int tbld_shim_orient2d(const double *a, const double *b, const double *c);
int tbld_shim_in_circle(const double *a, const double *b, const double *c, const double *p);

#ifdef __cplusplus
}
#endif

#endif /* TBLD_SHIM_H */
