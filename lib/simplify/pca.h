/* Internal PCA of face sets: moment sums that grow face by face, their plane, the 3x3 symmetric eigen-solver. */
#ifndef TBLD_SIMPLIFY_PCA_H
#define TBLD_SIMPLIFY_PCA_H

#include "../core/internal.h"
#include "terrabld/simplify.h"

/* Area-weighted moments of faces relative to a fixed origin o (pick a corner of the first face, so large
 * coordinates cancel before they are squared). */
typedef struct {
  double o[3];
  double area, first[3], second[6]; /* sum A, sum A g, sum of the exact second moments: xx yy zz xy xz yz */
  double nsum[3];                   /* sum of the faces' area vectors (orientation) */
} tbld__moments;

void tbld__moments_init(tbld__moments *s, const double o[3]);
/* Adds the triangle a, b, c. */
void tbld__moments_add(tbld__moments *s, const double *a, const double *b, const double *c);
/* The plane of the moments (rms and spread set, max_dist 0); TBLD_EDEGENERATE when it is not defined. */
int tbld__moments_plane(const tbld__moments *s, tbld_plane *p);
/* Eigenvalues (ascending) and unit eigenvectors (columns of v, v[3 * row + col]) of the symmetric m
 * (xx yy zz xy xz yz). */
void tbld__eigen_sym3(const double m[6], double val[3], double v[9]);

/* Sets p's area, rms, spread[0] and max_dist from faces faces[0..count) (NULL: all) against its plane. */
void tbld__plane_measure(const tbld_mesh *mesh, const uint32_t *faces, size_t count, tbld_plane *p);

#endif /* TBLD_SIMPLIFY_PCA_H */
