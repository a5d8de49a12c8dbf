/* Small inline vector and triangle helpers shared by the C modules. */
#ifndef TBLD_CORE_GEOM_H
#define TBLD_CORE_GEOM_H

#include <math.h>
#include "internal.h"

static inline void tbld__sub(const double *a, const double *b, double *o) {
  o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2];
}
static inline void tbld__cross(const double *a, const double *b, double *o) {
  o[0] = a[1] * b[2] - a[2] * b[1];
  o[1] = a[2] * b[0] - a[0] * b[2];
  o[2] = a[0] * b[1] - a[1] * b[0];
}
static inline double tbld__dot(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static inline double tbld__norm(const double *a) { return sqrt(tbld__dot(a, a)); }
static inline void tbld__normalize(double *a) {
  double n = tbld__norm(a);
  if (n > 0) { a[0] /= n; a[1] /= n; a[2] /= n; }
}
static inline const double *tbld__vtx(const tbld_mesh *m, size_t f, int k) { return m->xyz + 3 * (size_t)m->tri[3 * f + k]; }

/* Twice-area vector of face f: (b - a) x (c - a). */
static inline void tbld__tri_cross(const tbld_mesh *m, size_t f, double *o) {
  double u[3], v[3];
  const double *a = tbld__vtx(m, f, 0);
  tbld__sub(tbld__vtx(m, f, 1), a, u);
  tbld__sub(tbld__vtx(m, f, 2), a, v);
  tbld__cross(u, v, o);
}
static inline double tbld__tri_area(const tbld_mesh *m, size_t f) {
  double c[3];
  tbld__tri_cross(m, f, c);
  return 0.5 * tbld__norm(c);
}
static inline void tbld__tri_normal(const tbld_mesh *m, size_t f, double *o) {
  tbld__tri_cross(m, f, o);
  tbld__normalize(o);
}
/* Angle (radians) between vectors u and v; 0 if either is zero. atan2 form, accurate near 0 and pi. */
static inline double tbld__angle(const double *u, const double *v) {
  double c[3];
  tbld__cross(u, v, c);
  double s = tbld__norm(c), d = tbld__dot(u, v);
  if (s == 0 && d == 0) return 0;
  return atan2(s, d);
}
/* The three corner angles (radians) of face f. */
static inline void tbld__tri_angles(const tbld_mesh *m, size_t f, double *ang) {
  for (int k = 0; k < 3; k++) {
    double u[3], v[3];
    const double *p = tbld__vtx(m, f, k);
    tbld__sub(tbld__vtx(m, f, (k + 1) % 3), p, u);
    tbld__sub(tbld__vtx(m, f, (k + 2) % 3), p, v);
    ang[k] = tbld__angle(u, v);
  }
}
static inline void tbld__bbox(const double *xyz, size_t n, double *b) {
  for (int k = 0; k < 3; k++) { b[k] = INFINITY; b[k + 3] = -INFINITY; }
  for (size_t i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) {
      double x = xyz[3 * i + k];
      if (x < b[k]) b[k] = x;
      if (x > b[k + 3]) b[k + 3] = x;
    }
}

/* Merge map for exactly coincident vertices: map[i] = new index (first occurrence order). */
int tbld__weld_map(const double *xyz, size_t nv, uint32_t *map, size_t *out_kept);
/* A copy of a mesh with exactly coincident vertices merged. Returns a TBLD_ code. */
int tbld__mesh_weld(const tbld_mesh *in, tbld_mesh **out);

/* Even-odd test of (x, y) against ring p[0..n) of (x, y) points (crossing number; a point on the ring is
 * either side). */
static inline int tbld__point_in_ring(const double *p, size_t n, double x, double y) {
  int in = 0;
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const double *a = p + 2 * i, *b = p + 2 * j;
    if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0]) in = !in;
  }
  return in;
}

#endif /* TBLD_CORE_GEOM_H */
