/* Footprints: the set, and adding a polygon with its validation and unambiguous repairs. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../shim/shim.h"
#include "footprints_internal.h"

int tbld_footprints_new(tbld_context *ctx, const char *crs, tbld_footprints **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  tbld_footprints *fp = calloc(1, sizeof *fp);
  if (!fp) return tbld__error(ctx, TBLD_ENOMEM, "out of memory for a footprint set");
  if (crs && *crs) {
    int rc = tbld__crs_to_wkt(ctx, crs, &fp->crs);
    if (rc != TBLD_OK) {
      free(fp);
      return rc;
    }
  }
  *out = fp;
  return tbld__ok(ctx);
}

void tbld_footprints_free(tbld_footprints *fp) {
  if (!fp) return;
  for (size_t i = 0; i < fp->n; i++) free(fp->items[i].id), free(fp->items[i].xy), free(fp->items[i].sizes);
  free(fp->items);
  free(fp->crs);
  free(fp);
}

static const tbld__footprint *item(const tbld_footprints *fp, size_t i) {
  return fp && i < fp->n ? fp->items + i : NULL;
}

size_t tbld_footprints_count(tbld_context *ctx, const tbld_footprints *fp) {
  (void)ctx;
  return fp ? fp->n : 0;
}
const char *tbld_footprints_id(tbld_context *ctx, const tbld_footprints *fp, size_t i) {
  (void)ctx;
  return item(fp, i) ? item(fp, i)->id : "";
}
double tbld_footprints_height(tbld_context *ctx, const tbld_footprints *fp, size_t i) {
  (void)ctx;
  return item(fp, i) ? item(fp, i)->height : NAN;
}
int tbld_footprints_height_rule(tbld_context *ctx, const tbld_footprints *fp, size_t i) {
  (void)ctx;
  return item(fp, i) ? item(fp, i)->rule : TBLD_HEIGHT_UNKNOWN;
}
int tbld_footprints_set_materials(tbld_context *ctx, tbld_footprints *fp, size_t i, int wall, int roof) {
  TBLD_CHECK_ARG(ctx, fp && i < fp->n, "footprints is NULL or the footprint is out of range");
  if (wall < 0 || wall >= TBLD_MATERIAL_COUNT || roof < 0 || roof >= TBLD_MATERIAL_COUNT)
    return tbld__error(ctx, TBLD_EINVAL, "footprint '%s': materials %d and %d (want 0 to %d)", fp->items[i].id, wall,
                       roof, TBLD_MATERIAL_COUNT - 1);
  fp->items[i].wall_material = (uint8_t)wall, fp->items[i].roof_material = (uint8_t)roof;
  return tbld__ok(ctx);
}

int tbld_footprints_material(tbld_context *ctx, const tbld_footprints *fp, size_t i, int roof) {
  (void)ctx;
  return item(fp, i) ? (roof ? item(fp, i)->roof_material : item(fp, i)->wall_material) : TBLD_MATERIAL_NONE;
}

size_t tbld_footprints_num_rings(tbld_context *ctx, const tbld_footprints *fp, size_t i) {
  (void)ctx;
  return item(fp, i) ? item(fp, i)->nrings : 0;
}
const double *tbld_footprints_ring(tbld_context *ctx, const tbld_footprints *fp, size_t i, size_t r, size_t *npoints) {
  (void)ctx;
  const tbld__footprint *f = item(fp, i);
  if (npoints) *npoints = 0;
  if (!f || r >= f->nrings) return NULL;
  size_t off = 0;
  for (size_t k = 0; k < r; k++) off += f->sizes[k];
  if (npoints) *npoints = f->sizes[r];
  return f->xy + 2 * off;
}
const char *tbld_footprints_crs(tbld_context *ctx, const tbld_footprints *fp) {
  (void)ctx;
  return fp && fp->crs ? fp->crs : "";
}

double tbld__ring_area(const double *p, size_t n) {
  double a = 0.0;
  for (size_t i = 0; i < n; i++) {
    const double *u = p + 2 * i, *v = p + 2 * ((i + 1) % n);
    a += (u[0] - p[0]) * (v[1] - p[1]) - (v[0] - p[0]) * (u[1] - p[1]);
  }
  return 0.5 * a;
}

/* Drops repeated points and points on the line through their neighbours (straight or folding back),
 * within 1e-12 of the segment length; returns the number of points left. */
static size_t clean_ring(double *p, size_t n) {
  for (int changed = 1; changed && n >= 3;) {
    changed = 0;
    for (size_t i = 0; i < n && n >= 3;) {
      double *a = p + 2 * ((i + n - 1) % n), *b = p + 2 * i, *c = p + 2 * ((i + 1) % n);
      double ux = b[0] - a[0], uy = b[1] - a[1], wx = c[0] - a[0], wy = c[1] - a[1];
      double cross = ux * wy - uy * wx, scale = (fabs(ux) + fabs(uy) + fabs(wx) + fabs(wy));
      int same = b[0] == a[0] && b[1] == a[1];
      if (same || fabs(cross) <= 1e-12 * scale * scale) {
        memmove(b, b + 2, 2 * (n - i - 1) * sizeof(double));
        n--;
        changed = 1;
      } else {
        i++;
      }
    }
  }
  return n;
}

static void reverse_ring(double *p, size_t n) {
  for (size_t i = 0, j = n - 1; i < j; i++, j--) {
    double x = p[2 * i], y = p[2 * i + 1];
    p[2 * i] = p[2 * j], p[2 * i + 1] = p[2 * j + 1];
    p[2 * j] = x, p[2 * j + 1] = y;
  }
}

/* The outer ring running a->b and later b->a is a zero-width cut to a hole (a way some data encode holes):
 * the two loops it joins, of opposite turn, become the outer ring (the larger) and a hole. Repeats until no
 * such cut is left; loops of the same turn (two parts joined by a cut) are left for the crossing test. */
/* An edge of the outer ring under its undirected key: its lower end (x, then y) first. */
typedef struct {
  double k[4];
  size_t i;
  int reversed; /* the edge runs from the upper end to the lower */
} ring_edge;

static int cmp_ring_edge(const void *pa, const void *pb) {
  const ring_edge *a = pa, *b = pb;
  for (int t = 0; t < 4; t++)
    if (a->k[t] != b->k[t]) return a->k[t] < b->k[t] ? -1 : 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* The first cut: the least i, then the least j >= i + 2, whose edges i (a->b) and j (b->a) are one edge run
 * both ways. By sorting the edges on their undirected key: n log n for a ring of n points. *found 0: none;
 * -1: out of memory. */
static void find_bridge(const double *p, size_t n, size_t *bi, size_t *bj, int *found) {
  *found = 0;
  ring_edge *e = tbld__malloc(n + 1, sizeof *e);
  if (!e) {
    *found = -1;
    return;
  }
  for (size_t i = 0; i < n; i++) {
    const double *a = p + 2 * i, *b = p + 2 * ((i + 1) % n);
    int rev = b[0] < a[0] || (b[0] == a[0] && b[1] < a[1]);
    const double *lo = rev ? b : a, *hi = rev ? a : b;
    e[i] = (ring_edge){{lo[0], lo[1], hi[0], hi[1]}, i, rev};
  }
  qsort(e, n, sizeof *e, cmp_ring_edge);
  for (size_t g = 0, h; g < n; g = h) { /* a group of equal keys, by edge index */
    for (h = g + 1; h < n && e[h].k[0] == e[g].k[0] && e[h].k[1] == e[g].k[1] && e[h].k[2] == e[g].k[2] &&
                    e[h].k[3] == e[g].k[3]; h++)
      continue;
    for (size_t x = g; x < h; x++)
      for (size_t y = x + 1; y < h; y++)
        if (e[y].reversed != e[x].reversed && e[y].i >= e[x].i + 2 &&
            (!*found || e[x].i < *bi || (e[x].i == *bi && e[y].i < *bj))) {
          *found = 1, *bi = e[x].i, *bj = e[y].i;
          break; /* the least j for this i */
        }
  }
  free(e);
}

static int split_bridges(tbld__footprint *f) {
  for (;;) {
    size_t n = f->sizes[0], bi = 0, bj = 0;
    const double *p = f->xy;
    int found = 0;
    find_bridge(p, n, &bi, &bj, &found);
    if (found < 0) return TBLD_ENOMEM;
    if (!found) return TBLD_OK;
    size_t ci = bj - bi - 1, co = n - bj - 1 + bi; /* inner: p[i+1 .. j-1]; outer: p[j+1 .. n-1], p[0 .. i-1] */
    if (ci < 3 || co < 3) return TBLD_OK;
    size_t total = tbld__footprint_npoints(f);
    double *nxy = tbld__malloc(2 * total, sizeof(double));
    size_t *ns = tbld__malloc(f->nrings + 1, sizeof(size_t));
    if (!nxy || !ns) {
      free(nxy), free(ns);
      return TBLD_ENOMEM;
    }
    memcpy(nxy, p + 2 * (bj + 1), 2 * (n - bj - 1) * sizeof(double));
    memcpy(nxy + 2 * (n - bj - 1), p, 2 * bi * sizeof(double));
    memcpy(nxy + 2 * co, p + 2 * (bi + 1), 2 * ci * sizeof(double));
    double ao = tbld__ring_area(nxy, co), ai = tbld__ring_area(nxy + 2 * co, ci);
    if ((ao > 0) == (ai > 0)) {
      free(nxy), free(ns);
      return TBLD_OK;
    }
    if (fabs(ai) > fabs(ao)) { /* the larger loop is the outer ring */
      memcpy(nxy, p + 2 * (bi + 1), 2 * ci * sizeof(double));
      memcpy(nxy + 2 * ci, p + 2 * (bj + 1), 2 * (n - bj - 1) * sizeof(double));
      memcpy(nxy + 2 * (ci + n - bj - 1), p, 2 * bi * sizeof(double));
      size_t t = ci;
      ci = co, co = t;
    }
    memcpy(nxy + 2 * (co + ci), p + 2 * n, 2 * (total - n) * sizeof(double));
    ns[0] = co, ns[1] = ci;
    for (size_t r = 1; r < f->nrings; r++) ns[r + 1] = f->sizes[r];
    free(f->xy), free(f->sizes);
    f->xy = nxy, f->sizes = ns, f->nrings++;
  }
}

int tbld__point_in_footprint(const tbld__footprint *f, double x, double y) {
  if (!tbld__point_in_ring(f->xy, f->sizes[0], x, y)) return 0;
  size_t off = f->sizes[0];
  for (size_t r = 1; r < f->nrings; off += f->sizes[r], r++)
    if (tbld__point_in_ring(f->xy + 2 * off, f->sizes[r], x, y)) return 0;
  return 1;
}

size_t tbld__footprint_npoints(const tbld__footprint *f) {
  size_t n = 0;
  for (size_t r = 0; r < f->nrings; r++) n += f->sizes[r];
  return n;
}

static int grow_items(tbld_footprints *fp) {
  return tbld__grow((void **)&fp->items, &fp->cap, fp->n + 1, sizeof *fp->items);
}

int tbld__footprints_append(tbld_footprints *fp, const tbld__footprint *f) {
  size_t n = tbld__footprint_npoints(f);
  tbld__footprint g = *f;
  g.xy = tbld__malloc(2 * n, sizeof(double)), g.sizes = tbld__malloc(f->nrings, sizeof(size_t)), g.id = tbld__strdup(f->id);
  if (!g.xy || !g.sizes || !g.id || !grow_items(fp)) {
    free(g.xy), free(g.sizes), free(g.id);
    return TBLD_ENOMEM;
  }
  memcpy(g.xy, f->xy, 2 * n * sizeof(double));
  memcpy(g.sizes, f->sizes, f->nrings * sizeof(size_t));
  fp->items[fp->n++] = g;
  return TBLD_OK;
}

int tbld_footprints_add(tbld_context *ctx, tbld_footprints *fp, const char *id, const double *xy,
                        const size_t *ring_sizes, size_t nrings, double height, double min_height) {
  TBLD_CHECK_ARG(ctx, fp && xy && ring_sizes && nrings > 0, "footprints, xy or ring_sizes is NULL, or no ring");
  char idbuf[32];
  if (!id || !*id) snprintf(idbuf, sizeof idbuf, "#%zu", fp->n), id = idbuf;
  size_t total = 0;
  for (size_t r = 0; r < nrings; r++) total += ring_sizes[r];
  for (size_t k = 0; k < 2 * total; k++)
    if (!isfinite(xy[k]))
      return tbld__error(ctx, TBLD_EINVAL, "footprint '%s': point %zu has a non-finite coordinate", id, k / 2);
  if (!isnan(height) && !(height > 0 && height <= 1000))
    return tbld__error(ctx, TBLD_EINVAL, "footprint '%s': height %g m is not positive or is absurd (> 1000 m)", id, height);
  if (!(min_height >= 0) || (!isnan(height) && min_height >= height))
    return tbld__error(ctx, TBLD_EINVAL, "footprint '%s': min_height %g must be >= 0 and below the height %g", id,
                       min_height, height);
  tbld__footprint f = {NULL, NULL, NULL, 0, height, min_height, isnan(height) ? TBLD_HEIGHT_UNKNOWN : TBLD_HEIGHT_GIVEN,
                       TBLD_MATERIAL_NONE, TBLD_MATERIAL_NONE};
  f.xy = tbld__malloc(2 * total, sizeof(double));
  f.sizes = tbld__malloc(nrings, sizeof(size_t));
  f.id = tbld__strdup(id);
  int rc = TBLD_OK;
  if (!f.xy || !f.sizes || !f.id || !grow_items(fp)) {
    rc = tbld__error(ctx, TBLD_ENOMEM, "footprint '%s': out of memory", id);
    goto fail;
  }
  size_t in = 0, outp = 0;
  for (size_t r = 0; r < nrings; r++) {
    size_t n = ring_sizes[r];
    double *p = f.xy + 2 * outp;
    memcpy(p, xy + 2 * in, 2 * n * sizeof(double));
    in += n;
    if (n > 1 && p[0] == p[2 * n - 2] && p[1] == p[2 * n - 1]) n--; /* closed by repeating the first point */
    n = clean_ring(p, n);
    if (n < 3) {
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': %s %zu has fewer than 3 distinct points", id,
                       r ? "hole" : "outer ring", r);
      goto fail;
    }
    f.sizes[f.nrings++] = n;
    outp += n;
  }
  if ((rc = split_bridges(&f)) != TBLD_OK) {
    rc = tbld__error(ctx, rc, "footprint '%s': out of memory", id);
    goto fail;
  }
  tbld_shim_crossing x;
  if ((rc = tbld_shim_rings_cross(ctx, f.xy, f.sizes, f.nrings, &x)) != TBLD_OK) goto fail;
  if (x.found) {
    if (x.ring[0] == x.ring[1])
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': ring %zu crosses or touches itself near (%.3f, %.3f) "
                                         "(segments %zu and %zu)", id, x.ring[0], x.where[0], x.where[1], x.seg[0], x.seg[1]);
    else
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': rings %zu and %zu cross or touch near (%.3f, %.3f)", id,
                       x.ring[0] < x.ring[1] ? x.ring[0] : x.ring[1], x.ring[0] < x.ring[1] ? x.ring[1] : x.ring[0],
                       x.where[0], x.where[1]);
    goto fail;
  }
  outp = 0;
  for (size_t r = 0; r < f.nrings; outp += f.sizes[r], r++) { /* simple rings now: orient them */
    double *p = f.xy + 2 * outp, area = tbld__ring_area(p, f.sizes[r]);
    if (area == 0.0) {
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': %s %zu has no area", id, r ? "hole" : "outer ring", r);
      goto fail;
    }
    if ((r == 0) != (area > 0)) reverse_ring(p, f.sizes[r]); /* outer CCW, holes CW */
  }
  size_t off = f.sizes[0];
  for (size_t r = 1; r < f.nrings; off += f.sizes[r], r++) {
    const double *h = f.xy + 2 * off;
    if (!tbld__point_in_ring(f.xy, f.sizes[0], h[0], h[1])) {
      rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': hole %zu near (%.3f, %.3f) is outside the outer ring", id, r,
                       h[0], h[1]);
      goto fail;
    }
    size_t o2 = f.sizes[0];
    for (size_t s = 1; s < f.nrings; o2 += f.sizes[s], s++)
      if (s != r && tbld__point_in_ring(f.xy + 2 * o2, f.sizes[s], h[0], h[1])) {
        rc = tbld__error(ctx, TBLD_EINVAL, "footprint '%s': hole %zu lies inside hole %zu", id, r, s);
        goto fail;
      }
  }
  fp->items[fp->n++] = f;
  return tbld__ok(ctx);
fail:
  free(f.xy), free(f.sizes), free(f.id);
  return rc;
}
