/* Internal interface of U* (lib/ustar/): the side of a point against a shell, and the skirt along an open border. */
#ifndef TBLD_USTAR_INTERNAL_H
#define TBLD_USTAR_INTERNAL_H

#include "../core/internal.h"
#include "terrabld/ustar.h"
#include "../shim/shim.h"

/* The side of p against shell m: the sign of (p - q) . n with q the nearest point of m and n the
 * angle-weighted pseudo-normal there (the face's inside a face, the two faces' on an edge, the vertex's at
 * a vertex), so the sign is right for open and closed shells alike. 0 on the shell. */
typedef struct {
  const tbld_mesh *m;
  tbld_locator *loc;
  double *fn, *vn; /* unit face normals, angle-weighted vertex normals */
  int64_t *adj;    /* face across each edge (k: tri[k] -> tri[k+1]), -1 on a border */
} tbld__sider;

int tbld__sider_init(tbld_context *ctx, tbld__sider *s, const tbld_mesh *m);
void tbld__sider_free(tbld__sider *s);
/* *side in {-1, 0, 1}; n (may be NULL) receives the (unnormalised) pseudo-normal used. */
int tbld__side_of(tbld_context *ctx, const tbld__sider *s, const double p[3], int *side, double n[3]);

/* A with a vertical skirt along those of its border edges that B's xy box reaches, going up (dir > 0) or
 * down from the border to beyond B and A: B is then cut where it leaves A's domain, and its pieces beyond
 * the border are on the far side of the skirt. A's faces come first, so faces >= a->nt are the skirt's.
 * *out is NULL when A is closed or B reaches none of its border. */
int tbld__ustar_skirt(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int dir, tbld_mesh **out);

/* Corefines A with B as tbld_shim_corefine does, cluster by cluster on the worker threads: each connected
 * piece of B (pieces under one face of A together) with the faces of A its box meets. c[0] holds every face
 * of A (origin: its input face), A's vertices first in their order; c[1] the same for B. */
int tbld__ustar_corefine(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, tbld_shim_corefined c[2]);

/* tbld_ustar, with the input checks left out for the shells known valid: checked holds TBLD__CHECKED_A and
 * TBLD__CHECKED_B (0: both checked). */
enum { TBLD__CHECKED_A = 1, TBLD__CHECKED_B = 2, TBLD__NO_SKIRT = 4 /* B is not cut at A's border (tiles) */ };
int tbld__ustar_run(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int keep_a, int keep_b, int checked,
                    tbld_mesh **out, tbld_ustar_report *report);

/* Whether j, the union of solids x and y made by U* (lib/ustar/join_check.c), is fit for the next join: its
 * topology checked in full (closed, an oriented 2-manifold, no degenerate or duplicate face) and the exact
 * self-intersection test run for the faces that have a point neither x nor y has (where the cut and the
 * separation of touches made new points) and the faces around them, each against every face. Faces with
 * old points only are faces of x or y as they were, which corefinement leaves crossing nothing. */
int tbld__join_fit(tbld_context *ctx, const tbld_mesh *x, const tbld_mesh *y, const tbld_mesh *j, int *fit);

/* Rounding slivers of a stitched shell cleaned: vertices joined by an edge shorter than 1024 ulps of the
 * largest coordinate merged (the lower index stays), faces left with a repeated vertex removed, faces then on
 * the same three vertices cancelled in opposite pairs, copies dropped. *out is NULL when nothing needed it;
 * *collapsed: edges collapsed. */
int tbld__ustar_clean(const tbld_mesh *in, tbld_mesh **out, size_t *collapsed);

/* Caps of a stitched shell (a corner within 1e-4 rad of a straight angle: three points of a cut rounded onto
 * one line) flipped away in place, each with its neighbour of the same label and object across the long edge,
 * where the two new faces face as that neighbour did; *flipped: the flips. */
int tbld__ustar_flip_caps(tbld_mesh *m, size_t *flipped);

/* Where two solids of a union touch along an edge or at a corner only (not a 2-manifold there), each fan of
 * faces around such a vertex gets its own copy, moved gap into its solid; *moved: the copies. *out is always
 * a new mesh on success. */
int tbld__unpinch(const tbld_mesh *m, double gap, tbld_mesh **out, size_t *moved);

/* The 3D alpha wrap of solid m (lib/ustar/repair.c), simplified within 2.5 offsets of m's faces: outward, faces
 * labelled by their normal (roof, base, wall) and given the object id. */
int tbld__solid_wrap(tbld_context *ctx, const tbld_mesh *m, double alpha, double offset, int32_t object, tbld_mesh **out);

#endif /* TBLD_USTAR_INTERNAL_H */
