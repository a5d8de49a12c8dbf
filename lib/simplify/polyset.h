/* Internal polyset: its layout and the builder the clustering fills polygon by polygon. */
#ifndef TBLD_SIMPLIFY_POLYSET_H
#define TBLD_SIMPLIFY_POLYSET_H

#include "../core/internal.h"
#include "../core/versioned.h"
#include "terrabld/simplify.h"

struct tbld_polyset {
  size_t n, ncontours;
  size_t mesh_nv, mesh_nt; /* the mesh it was clustered from */
  double *tol;             /* per polygon: half its tolerance, for the chains (the plane took the other half) */
  tbld_plane *plane;
  uint8_t *label;
  uint8_t *material;       /* per polygon: TBLD_MATERIAL_* */
  uint8_t *hf;             /* per polygon: 1 for a height field (terrain TIN) */
  int32_t *object;
  size_t *face_off;    /* n + 1: polygon i covers faces[face_off[i] .. face_off[i + 1]) */
  uint32_t *faces;
  size_t *contour_off; /* n + 1: polygon i has contours contour_off[i] .. contour_off[i + 1] */
  size_t *pt_off;      /* ncontours + 1: contour c is pts[pt_off[c] .. pt_off[c + 1]) */
  uint32_t *pts;
};

/* Growing arrays of a polyset under construction over mesh m. */
typedef struct {
  const tbld_mesh *m;
  tbld_polyset ps;
  size_t cap_poly, cap_faces, cap_contours, cap_pts;
} tbld__polyset_builder;

void tbld__polyset_builder_init(tbld__polyset_builder *b, const tbld_mesh *m);
/* Adds the polygon (a height field if heightfield) of faces[0..n) on plane p (measured again over them); its contours are their borders,
 * the outer one (largest, counter-clockwise about the normal) first. TBLD_ENOMEM on failure. */
int tbld__polyset_builder_add(tbld__polyset_builder *b, const tbld_plane *p, const uint32_t *faces, size_t n,
                              double tol, int heightfield);
/* Hands the set over (*out) and leaves the builder empty. */
int tbld__polyset_builder_finish(tbld_context *ctx, tbld__polyset_builder *b, tbld_polyset **out);
void tbld__polyset_builder_free(tbld__polyset_builder *b);

/* Which vertices of mesh the triangulation keeps (keep[v], room for mesh->nv): the border, the corners
 * (met by three or more polygons, or twice by one) and what Douglas-Peucker keeps of each chain between
 * corners within the smaller tol of its two polygons, each chain decided once for both. */
int tbld__polyset_chains(const tbld_polyset *ps, const tbld_mesh *mesh, uint8_t *keep);

/* TBLD_EINVAL (with the message) for options out of range. */
int tbld__triangulate_options_take(tbld_context *ctx, const tbld_triangulate_options *in, tbld_triangulate_options *o);

#endif /* TBLD_SIMPLIFY_POLYSET_H */
