/* Terrain heights under footprints: point queries and polygon samples on a grid (its full-resolution
 * TIN) or on a terrain mesh (a bucket grid over its triangles). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../model/grid_internal.h"
#include "ground.h"

/* ---- grid ---- */

static int grid_z(const tbld_grid *g, double x, double y, double *z) {
  const tbld_grid_geometry *G = &g->geom;
  double u = (x - G->x0) / G->dx, v = (y - G->y0) / G->dy;
  if (!(u >= 0 && v >= 0 && u <= (double)(G->nx - 1) && v <= (double)(G->ny - 1))) return 0;
  size_t i = (size_t)u, j = (size_t)v;
  if (i > G->nx - 2) i = G->nx - 2;
  if (j > G->ny - 2) j = G->ny - 2;
  u -= (double)i, v -= (double)j;
  const double *c = g->z + j * G->nx + i;
  double a = c[0], b = c[1], cc = c[G->nx], d = c[G->nx + 1]; /* SW, SE, NW, NE */
  if (isnan(a) || isnan(b) || isnan(cc) || isnan(d)) return 0;
  if (tbld__diagonal_sw_ne(a, b, cc, d)) /* the diagonal of tbld_terrain_from_grid */
    *z = u >= v ? a + u * (b - a) + v * (d - b) : a + u * (d - cc) + v * (cc - a);
  else /* SE-NW */
    *z = u + v <= 1 ? a + u * (b - a) + v * (cc - a) : d + (1 - u) * (cc - d) + (1 - v) * (b - d);
  return 1;
}

/* ---- mesh ---- */

static void cell_range(const tbld__sampler *s, double x0, double y0, double x1, double y1, size_t r[4]) {
  double cx0 = floor((x0 - s->bx0) / s->cell), cy0 = floor((y0 - s->by0) / s->cell);
  double cx1 = floor((x1 - s->bx0) / s->cell), cy1 = floor((y1 - s->by0) / s->cell);
  r[0] = (size_t)fmin(fmax(cx0, 0), (double)s->ncx - 1), r[1] = (size_t)fmin(fmax(cy0, 0), (double)s->ncy - 1);
  r[2] = (size_t)fmin(fmax(cx1, 0), (double)s->ncx - 1), r[3] = (size_t)fmin(fmax(cy1, 0), (double)s->ncy - 1);
}

static int build_buckets(tbld__sampler *s) {
  const tbld_mesh *m = s->m;
  double b[6] = {INFINITY, INFINITY, 0, -INFINITY, -INFINITY, 0};
  for (size_t v = 0; v < m->nv; v++)
    for (int k = 0; k < 2; k++) b[k] = fmin(b[k], m->xyz[3 * v + k]), b[3 + k] = fmax(b[3 + k], m->xyz[3 * v + k]);
  if (!m->nv) b[0] = b[1] = b[3] = b[4] = 0;
  s->bx0 = b[0], s->by0 = b[1];
  double w = b[3] - b[0], h = b[4] - b[1];
  s->cell = sqrt((w * h > 0 ? w * h : 1.0) / (double)(m->nt ? m->nt : 1)) * 2.0;
  if (!(s->cell > 0)) s->cell = 1.0;
  s->ncx = (size_t)(w / s->cell) + 1, s->ncy = (size_t)(h / s->cell) + 1;
  if (s->ncx * s->ncy > 4 * m->nt + 16) s->ncx = s->ncy = (size_t)sqrt((double)m->nt) + 1, s->cell = fmax(w, h) / (double)s->ncx + 1e-9;
  size_t nc = s->ncx * s->ncy;
  s->off = tbld__calloc(nc + 1, sizeof(size_t));
  if (!s->off) return 0;
  for (int pass = 0; pass < 2; pass++) {
    for (size_t f = 0; f < m->nt; f++) {
      const uint32_t *t = m->tri + 3 * f;
      const double *p = m->xyz + 3 * (size_t)t[0], *q = m->xyz + 3 * (size_t)t[1], *r = m->xyz + 3 * (size_t)t[2];
      size_t c[4];
      cell_range(s, fmin(p[0], fmin(q[0], r[0])), fmin(p[1], fmin(q[1], r[1])), fmax(p[0], fmax(q[0], r[0])),
                 fmax(p[1], fmax(q[1], r[1])), c);
      for (size_t cy = c[1]; cy <= c[3]; cy++)
        for (size_t cx = c[0]; cx <= c[2]; cx++) {
          size_t k = cy * s->ncx + cx;
          if (pass == 0) s->off[k + 1]++;
          else s->items[s->fill[k]++] = (uint32_t)f;
        }
    }
    if (pass == 0) {
      for (size_t k = 0; k < nc; k++) s->off[k + 1] += s->off[k];
      s->items = tbld__malloc(s->off[nc] + 1, sizeof(uint32_t));
      s->fill = tbld__malloc(nc + 1, sizeof(size_t));
      if (!s->items || !s->fill) return 0;
      memcpy(s->fill, s->off, nc * sizeof(size_t));
    }
  }
  return 1;
}

/* z of face f at (x, y) if (x, y) is inside its projection (with a small tolerance). */
static int face_z(const tbld_mesh *m, size_t f, double x, double y, double *z) {
  const uint32_t *t = m->tri + 3 * f;
  const double *a = m->xyz + 3 * (size_t)t[0], *b = m->xyz + 3 * (size_t)t[1], *c = m->xyz + 3 * (size_t)t[2];
  double det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
  if (det == 0) return 0;
  double l1 = ((x - a[0]) * (c[1] - a[1]) - (y - a[1]) * (c[0] - a[0])) / det;
  double l2 = ((b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0])) / det;
  double l0 = 1 - l1 - l2, eps = -1e-9;
  if (l0 < eps || l1 < eps || l2 < eps) return 0;
  *z = l0 * a[2] + l1 * b[2] + l2 * c[2];
  return 1;
}

static int mesh_z(const tbld__sampler *s, double x, double y, double *z) {
  if (x < s->bx0 || y < s->by0) return 0;
  size_t c[4];
  cell_range(s, x, y, x, y, c);
  size_t k = c[1] * s->ncx + c[0];
  for (size_t i = s->off[k]; i < s->off[k + 1]; i++)
    if (face_z(s->m, s->items[i], x, y, z)) return 1;
  return 0;
}

/* ---- common ---- */

int tbld__sampler_init(tbld__sampler *s, const tbld_grid *g, const tbld_mesh *m) {
  memset(s, 0, sizeof *s);
  s->g = g;
  s->m = m;
  if (!g && !m) return 1;
  if (m && (!(s->stamp = tbld__calloc(m->nv, sizeof(uint32_t))) || !build_buckets(s))) {
    tbld__sampler_free(s);
    return 0;
  }
  return 1;
}

void tbld__sampler_free(tbld__sampler *s) {
  free(s->off), free(s->items), free(s->fill), free(s->zs), free(s->stamp);
  memset(s, 0, sizeof *s);
}

int tbld__sampler_z(const tbld__sampler *s, double x, double y, double *z) {
  return s->g ? grid_z(s->g, x, y, z) : mesh_z(s, x, y, z);
}

static int push(tbld__sampler *s, double z) {
  if (!tbld__grow((void **)&s->zs, &s->capz, s->nz + 1, sizeof *s->zs)) return 0;
  s->zs[s->nz++] = z;
  return 1;
}


int tbld__sampler_polygon(tbld__sampler *s, const tbld__footprint *f, double *zlow) {
  s->nz = 0;
  size_t n = tbld__footprint_npoints(f);
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (size_t k = 0; k < n; k++) { /* the footprint's own points */
    double x = f->xy[2 * k], y = f->xy[2 * k + 1], z;
    x0 = fmin(x0, x), y0 = fmin(y0, y), x1 = fmax(x1, x), y1 = fmax(y1, y);
    if (!tbld__sampler_z(s, x, y, &z)) return TBLD__OUTSIDE;
    if (!push(s, z)) return TBLD__NOMEM;
  }
  double low = INFINITY;
  if (s->g) { /* samples inside; the lowest over every cell touching the bounding box (a safe bound) */
    const tbld_grid_geometry *G = &s->g->geom;
    double i0 = floor((x0 - G->x0) / G->dx), i1 = ceil((x1 - G->x0) / G->dx);
    double j0 = floor((y0 - G->y0) / G->dy), j1 = ceil((y1 - G->y0) / G->dy);
    i0 = fmax(i0, 0), j0 = fmax(j0, 0), i1 = fmin(i1, (double)G->nx - 1), j1 = fmin(j1, (double)G->ny - 1);
    for (size_t j = (size_t)j0; j <= (size_t)j1; j++)
      for (size_t i = (size_t)i0; i <= (size_t)i1; i++) {
        double z = s->g->z[j * G->nx + i];
        if (isnan(z)) continue;
        low = fmin(low, z);
        if (tbld__point_in_footprint(f, G->x0 + (double)i * G->dx, G->y0 + (double)j * G->dy) && !push(s, z)) return TBLD__NOMEM;
      }
  } else { /* vertices of the faces in the cells of the bounding box, each once */
    if (++s->cur == 0) memset(s->stamp, 0, s->m->nv * sizeof(uint32_t)), s->cur = 1;
    size_t c[4];
    cell_range(s, x0, y0, x1, y1, c);
    for (size_t cy = c[1]; cy <= c[3]; cy++)
      for (size_t cx = c[0]; cx <= c[2]; cx++) {
        size_t k = cy * s->ncx + cx;
        for (size_t i = s->off[k]; i < s->off[k + 1]; i++) {
          const uint32_t *t = s->m->tri + 3 * (size_t)s->items[i];
          const double *a = s->m->xyz + 3 * (size_t)t[0], *b = s->m->xyz + 3 * (size_t)t[1], *c = s->m->xyz + 3 * (size_t)t[2];
          if (fmax(a[0], fmax(b[0], c[0])) <= x0 || fmin(a[0], fmin(b[0], c[0])) >= x1 ||
              fmax(a[1], fmax(b[1], c[1])) <= y0 || fmin(a[1], fmin(b[1], c[1])) >= y1)
            continue; /* the face's box misses the footprint's or touches it only on a side, where the faces
                         inside have the same heights */
          for (int v = 0; v < 3; v++) { /* every vertex of a face over the footprint's box bounds the low point */
            uint32_t vi = t[v];
            if (s->stamp[vi] == s->cur) continue;
            s->stamp[vi] = s->cur;
            const double *p = s->m->xyz + 3 * (size_t)vi;
            low = fmin(low, p[2]);
            if (tbld__point_in_footprint(f, p[0], p[1]) && !push(s, p[2])) return TBLD__NOMEM;
          }
        }
      }
  }
  for (size_t k = 0; k < s->nz; k++) low = fmin(low, s->zs[k]);
  *zlow = low;
  return TBLD_OK;
}

/* The ground reference of a sample set (sorted in place when a rank is needed). */
double tbld__ground_ref(double *z, size_t n, int ground, double percentile) {
  if (ground == TBLD_GROUND_MEAN) {
    double s = 0;
    for (size_t i = 0; i < n; i++) s += z[i];
    return s / (double)n;
  }
  qsort(z, n, sizeof *z, tbld__cmp_double);
  double p = ground == TBLD_GROUND_MIN ? 0 : ground == TBLD_GROUND_MAX ? 100 : ground == TBLD_GROUND_MEDIAN ? 50 : percentile;
  double r = p / 100.0 * (double)(n - 1);
  size_t i = (size_t)floor(r);
  if (i + 1 >= n) return z[n - 1];
  return z[i] + (r - (double)i) * (z[i + 1] - z[i]);
}
