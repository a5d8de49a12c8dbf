/* PCA of face sets: exact area-weighted second moments of triangles, a cyclic Jacobi 3x3 eigen-solver, planes. */
#include <float.h>
#include <math.h>
#include <string.h>

#include "../core/geom.h"
#include "pca.h"

void tbld__moments_init(tbld__moments *s, const double o[3]) {
  memset(s, 0, sizeof *s);
  memcpy(s->o, o, sizeof s->o);
}

void tbld__moments_add(tbld__moments *s, const double *a, const double *b, const double *c) {
  double p[3][3], u[3], v[3], n[3];
  for (int k = 0; k < 3; k++) p[0][k] = a[k] - s->o[k], p[1][k] = b[k] - s->o[k], p[2][k] = c[k] - s->o[k];
  tbld__sub(p[1], p[0], u), tbld__sub(p[2], p[0], v), tbld__cross(u, v, n);
  double area = 0.5 * tbld__norm(n);
  if (!(area > 0)) return;
  /* over a triangle: integral of x x^T = A/12 (sum of v v^T + 9 g g^T), g the centroid */
  double g[3];
  for (int k = 0; k < 3; k++) g[k] = (p[0][k] + p[1][k] + p[2][k]) / 3.0;
  static const int I[6] = {0, 1, 2, 0, 0, 1}, J[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 6; e++) {
    double q = 9 * g[I[e]] * g[J[e]];
    for (int k = 0; k < 3; k++) q += p[k][I[e]] * p[k][J[e]];
    s->second[e] += area / 12.0 * q;
  }
  s->area += area;
  for (int k = 0; k < 3; k++) s->first[k] += area * g[k], s->nsum[k] += 0.5 * n[k];
}

void tbld__eigen_sym3(const double m[6], double val[3], double v[9]) {
  double a[3][3] = {{m[0], m[3], m[4]}, {m[3], m[1], m[5]}, {m[4], m[5], m[2]}};
  double q[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    double diag = fabs(a[0][0]) + fabs(a[1][1]) + fabs(a[2][2]);
    if (off <= DBL_EPSILON * DBL_EPSILON * diag || off == 0) break;
    for (int p = 0; p < 2; p++)
      for (int r = p + 1; r < 3; r++) {
        if (a[p][r] == 0) continue;
        /* the rotation that zeroes a[p][r] (Golub & Van Loan's symmetric Schur step) */
        double theta = (a[r][r] - a[p][p]) / (2 * a[p][r]);
        double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), s = t * c;
        for (int k = 0; k < 3; k++) { /* columns p, r */
          double x = a[k][p], y = a[k][r];
          a[k][p] = c * x - s * y, a[k][r] = s * x + c * y;
        }
        for (int k = 0; k < 3; k++) { /* rows p, r */
          double x = a[p][k], y = a[r][k];
          a[p][k] = c * x - s * y, a[r][k] = s * x + c * y;
        }
        for (int k = 0; k < 3; k++) {
          double x = q[k][p], y = q[k][r];
          q[k][p] = c * x - s * y, q[k][r] = s * x + c * y;
        }
      }
  }
  int idx[3] = {0, 1, 2};
  for (int i = 1; i < 3; i++) /* ascending */
    for (int j = i; j > 0 && a[idx[j]][idx[j]] < a[idx[j - 1]][idx[j - 1]]; j--) {
      int t = idx[j];
      idx[j] = idx[j - 1], idx[j - 1] = t;
    }
  for (int c = 0; c < 3; c++) {
    val[c] = a[idx[c]][idx[c]];
    for (int r = 0; r < 3; r++) v[3 * r + c] = q[r][idx[c]];
  }
}

int tbld__moments_plane(const tbld__moments *s, tbld_plane *p) {
  memset(p, 0, sizeof *p);
  if (!(s->area > 0)) return TBLD_EDEGENERATE;
  double g[3], cov[6];
  for (int k = 0; k < 3; k++) g[k] = s->first[k] / s->area;
  static const int I[6] = {0, 1, 2, 0, 0, 1}, J[6] = {0, 1, 2, 1, 2, 2};
  for (int e = 0; e < 6; e++) cov[e] = s->second[e] / s->area - g[I[e]] * g[J[e]];
  double val[3], v[9];
  tbld__eigen_sym3(cov, val, v);
  /* a plane needs two clear directions: the middle spread well above rounding of the largest */
  if (!(val[1] > 1e-12 * val[2]) || !(val[2] > 0)) return TBLD_EDEGENERATE;
  double n[3] = {v[0], v[3], v[6]};
  tbld__normalize(n);
  if (tbld__dot(n, s->nsum) < 0)
    for (int k = 0; k < 3; k++) n[k] = -n[k];
  for (int k = 0; k < 3; k++) p->point[k] = s->o[k] + g[k], p->normal[k] = n[k];
  for (int k = 0; k < 3; k++) p->spread[k] = val[k] > 0 ? val[k] : 0;
  p->rms = sqrt(p->spread[0]);
  p->area = s->area;
  return TBLD_OK;
}

void tbld__plane_measure(const tbld_mesh *mesh, const uint32_t *faces, size_t count, tbld_plane *p) {
  /* the distances straight from the plane: the squared distance integrated exactly over each face, free of
   * the cancellation in the covariance (whose smallest eigenvalue is only good to rounding of the largest) */
  double sq = 0, area = 0;
  p->max_dist = 0;
  for (size_t i = 0; i < count; i++) {
    size_t f = faces ? faces[i] : i;
    double d[3];
    for (int k = 0; k < 3; k++) {
      double r[3];
      tbld__sub(tbld__vtx(mesh, f, k), p->point, r);
      d[k] = tbld__dot(r, p->normal);
      if (fabs(d[k]) > p->max_dist) p->max_dist = fabs(d[k]);
    }
    double a = tbld__tri_area(mesh, f);
    area += a;
    sq += a / 6.0 * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[0] * d[1] + d[1] * d[2] + d[0] * d[2]);
  }
  p->area = area;
  p->spread[0] = area > 0 ? sq / area : 0;
  p->rms = sqrt(p->spread[0]);
}

int tbld_mesh_fit_plane(tbld_context *ctx, const tbld_mesh *mesh, const uint32_t *faces, size_t n, tbld_plane *out) {
  TBLD_CHECK_ARG(ctx, mesh && out, "mesh or out is NULL");
  size_t count = faces ? n : mesh->nt;
  for (size_t i = 0; faces && i < n; i++)
    if (faces[i] >= mesh->nt)
      return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_fit_plane: face %u of %zu out of range (the mesh has %zu)",
                         faces[i], i, mesh->nt);
  if (!count) return tbld__error(ctx, TBLD_EDEGENERATE, "tbld_mesh_fit_plane: no face");
  tbld__moments s;
  tbld__moments_init(&s, tbld__vtx(mesh, faces ? faces[0] : 0, 0));
  for (size_t i = 0; i < count; i++) {
    size_t f = faces ? faces[i] : i;
    tbld__moments_add(&s, tbld__vtx(mesh, f, 0), tbld__vtx(mesh, f, 1), tbld__vtx(mesh, f, 2));
  }
  int rc = tbld__moments_plane(&s, out);
  if (rc != TBLD_OK)
    return tbld__error(ctx, rc, "tbld_mesh_fit_plane: the %zu face(s) have no area or lie along a line: no plane", count);
  tbld__plane_measure(mesh, faces, count, out);
  return tbld__ok(ctx);
}
