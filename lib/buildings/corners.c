/* What the overlay does at vertices where cells meet: pinch cells where four walls would meet at one
 * vertical edge, and vertex copies where buildings touch only at a corner. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "corners.h"

#define TBLD_PI 3.14159265358979323846
#define PINCH_RADIUS 0.05 /* metres: a pinch cell's radius, less where other edges come closer */

/* One edge from a vertex: its direction, length, far end, and the roof and footprint of the cell on its
 * counter-clockwise side (-inf, -1: uncovered). */
typedef struct {
  double ang, len;
  uint32_t w;
  double h;
  int32_t fp;
} spoke;

static int cmp_spoke(const void *a, const void *b) {
  double x = ((const spoke *)a)->ang, y = ((const spoke *)b)->ang;
  return (x > y) - (x < y);
}

/* Whether the roofs h of the k cells around a vertex (counter-clockwise, -inf where uncovered) would make
 * the block's shell pinch: some height z at which the cells reaching z form more than one arc within a run
 * of covered cells. Runs apart from each other (a corner touch) are not a pinch: those get vertex copies. */
static int pinched(const double *h, size_t k) {
  size_t start = k;
  for (size_t i = 0; i < k; ++i)
    if (isinf(h[i])) start = i;
  for (size_t i = 0; i < k; ++i) {
    double z = h[i];
    if (isinf(z)) continue;
    size_t arcs = 0;
    if (start == k) { /* all covered: arcs around the circle */
      for (size_t j = 0; j < k; ++j) arcs += h[j] >= z && h[(j + k - 1) % k] < z;
      if (arcs > 1) return 1;
      continue;
    }
    size_t a = i, b = i; /* the run holding cell i, from the uncovered cell before it to the one after */
    while (!isinf(h[(a + k - 1) % k])) a = (a + k - 1) % k;
    while (!isinf(h[(b + 1) % k])) b = (b + 1) % k;
    for (size_t j = a;; j = (j + 1) % k) {
      arcs += h[j] >= z && (j == a || h[(j + k - 1) % k] < z);
      if (j == b) break;
    }
    if (arcs > 1) return 1;
  }
  return 0;
}

/* The spokes of vertex v sorted by direction into sp (its degree of them); whether its cells pinch. */
static int vertex_spokes(const tbld__arr_cover *A, const double *roof, uint32_t v, spoke *sp, double *hs) {
  const tbld_shim_dcel *d = &A->d;
  size_t k = d->vhalf_off[v + 1] - d->vhalf_off[v];
  double px = d->xy[2 * v], py = d->xy[2 * v + 1];
  for (size_t i = 0; i < k; i++) {
    uint32_t o = d->vhalf[d->vhalf_off[v] + i] ^ 1u, w = d->htarget[o]; /* from v: its left face is CCW of it */
    double dx = d->xy[2 * w] - px, dy = d->xy[2 * w + 1] - py;
    uint32_t f = d->hface[o];
    int32_t c = A->bid[f] == UINT32_MAX ? -1 : A->fp[A->bid[f]];
    sp[i] = (spoke){atan2(dy, dx), hypot(dx, dy), w, c >= 0 ? roof[c] : -HUGE_VAL, c};
  }
  qsort(sp, k, sizeof *sp, cmp_spoke);
  for (size_t i = 0; i < k; i++) hs[i] = sp[i].h;
  return pinched(hs, k);
}

/* The distance from vertex v to the nearest edge not touching it, and to its own edges' far ends. */
static double clearance(const tbld_shim_dcel *d, uint32_t v, const spoke *sp, size_t k) {
  double px = d->xy[2 * v], py = d->xy[2 * v + 1], dmin = HUGE_VAL;
  for (size_t e = 0; e < d->ne; e++) {
    uint32_t s = d->htarget[2 * e + 1], t = d->htarget[2 * e];
    if (s == v || t == v) continue;
    double ax = d->xy[2 * s], ay = d->xy[2 * s + 1], ux = d->xy[2 * t] - ax, uy = d->xy[2 * t + 1] - ay;
    double L2 = ux * ux + uy * uy;
    double q = L2 > 0 ? fmin(fmax(((px - ax) * ux + (py - ay) * uy) / L2, 0.0), 1.0) : 0.0;
    dmin = fmin(dmin, hypot(ax + q * ux - px, ay + q * uy - py));
  }
  for (size_t i = 0; i < k; i++) dmin = fmin(dmin, sp[i].len);
  return dmin;
}

/* The ring of the pinch cell around v (radius r): a point on each spoke, and more on the circle where two
 * spokes are 120 degrees apart or more; returns its size. */
static size_t pinch_ring(const tbld_shim_dcel *d, uint32_t v, const spoke *sp, size_t k, double r,
                         tbld_shim_arr_point *ring) {
  double px = d->xy[2 * v], py = d->xy[2 * v + 1];
  size_t n = 0;
  for (size_t i = 0; i < k; ++i) {
    ring[n++] = (tbld_shim_arr_point){0, 0, (int32_t)v, (int32_t)sp[i].w, r / sp[i].len};
    double a = sp[i].ang, gap = (i + 1 < k ? sp[i + 1].ang : sp[0].ang + 2 * TBLD_PI) - a;
    int extra = (int)ceil(gap / (2 * TBLD_PI / 3)) - 1; /* chords over less than 120 degrees stay in their cell */
    for (int j = 1; j <= extra; ++j) {
      double b = a + gap * j / (extra + 1);
      ring[n++] = (tbld_shim_arr_point){px + r * cos(b), py + r * sin(b), -1, -1, 0};
    }
  }
  return n;
}

/* The most edges any vertex of d has. */
static size_t max_degree(const tbld_shim_dcel *d) {
  size_t m = 0;
  for (size_t v = 0; v < d->nv; v++)
    if (d->vhalf_off[v + 1] - d->vhalf_off[v] > m) m = d->vhalf_off[v + 1] - d->vhalf_off[v];
  return m;
}

int tbld__overlay_pinch_cells(tbld_context *ctx, tbld_shim_arr *arr, const tbld__arr_cover *A, double **roof,
                              int32_t **alias, size_t *nroof, size_t *added) {
  const tbld_shim_dcel *d = &A->d;
  size_t maxk = max_degree(d);
  *added = 0;
  spoke *sp = tbld__malloc(maxk + 1, sizeof *sp);
  double *hs = tbld__malloc(maxk + 1, sizeof *hs);
  tbld_shim_arr_point *ring = tbld__malloc(4 * maxk + 4, sizeof *ring);
  uint8_t *found = tbld__calloc(d->nv + 1, 1);
  int rc = sp && hs && ring && found ? TBLD_OK : TBLD_ENOMEM;
  size_t nfound = 0, cap = *nroof;
  for (uint32_t v = 0; rc == TBLD_OK && v < d->nv; v++) /* all found first, on the arrangement as it is */
    if (d->vhalf_off[v + 1] - d->vhalf_off[v] >= 4 && vertex_spokes(A, *roof, v, sp, hs)) found[v] = 1, nfound++;
  void **const grow[] = {(void **)roof, (void **)alias};
  const size_t elem[] = {sizeof **roof, sizeof **alias};
  if (rc == TBLD_OK && nfound && !tbld__grow_arrays(&cap, *nroof + nfound, grow, elem, 2)) rc = TBLD_ENOMEM;
  for (uint32_t v = 0; rc == TBLD_OK && v < d->nv; v++) {
    if (!found[v]) continue;
    size_t k = d->vhalf_off[v + 1] - d->vhalf_off[v];
    vertex_spokes(A, *roof, v, sp, hs);
    double r = fmin(PINCH_RADIUS, 0.3 * clearance(d, v, sp, k)), top = -HUGE_VAL;
    int32_t best = -1;
    for (size_t i = 0; i < k; i++)
      if (sp[i].fp >= 0 && (best < 0 || sp[i].h > top)) top = sp[i].h, best = sp[i].fp;
    size_t id = (*nroof)++;
    (*roof)[id] = top, (*alias)[id] = (*alias)[best];
    rc = tbld_shim_arr_add_ring(ctx, arr, pinch_ring(d, v, sp, k, r, ring), ring, (int32_t)id);
    ++*added;
  }
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "footprint overlay: out of memory");
  free(sp), free(hs), free(ring), free(found);
  return rc;
}

/* A copy of v for each face of faces[0 .. n), at (x, y). */
static int add_copy(tbld__vcopies *V, uint32_t v, const uint32_t *faces, size_t n, double x, double y) {
  if (!tbld__grow((void **)&V->xy, &V->capxy, V->nxy + 2, sizeof *V->xy) ||
      !tbld__grow((void **)&V->c, &V->cap, V->n + n, sizeof *V->c))
    return 0;
  uint32_t id = (uint32_t)(V->nxy / 2);
  V->xy[V->nxy++] = x, V->xy[V->nxy++] = y;
  for (size_t i = 0; i < n; i++) {
    V->c[V->n] = (tbld__vcopy){faces[i], id, V->head[v]};
    V->head[v] = (int32_t)V->n++;
  }
  return 1;
}

/* The copies of vertex v: the k halfedges ending at it, clockwise, have the covered or uncovered sectors
 * on their left; each run of covered sectors but the first gets a copy, 1 mm into its wedge. faces and ang
 * are scratch of k entries. */
static int vertex_copies(const tbld__arr_cover *A, tbld__vcopies *V, uint32_t v, uint32_t *faces, double *ang) {
  const tbld_shim_dcel *d = &A->d;
  const uint32_t *hs = d->vhalf + d->vhalf_off[v];
  size_t k = d->vhalf_off[v + 1] - d->vhalf_off[v], ncov = 0, start = k;
  for (size_t i = 0; i < k; ++i) {
    if (tbld__arr_covered(A, d->hface[hs[i]])) ++ncov;
    else if (start == k) start = i;
  }
  if (ncov < 2 || ncov == k) return 1;
  double px = d->xy[2 * v], py = d->xy[2 * v + 1], shortest = HUGE_VAL;
  for (size_t i = 0; i < k; ++i) {
    uint32_t s = d->htarget[hs[i] ^ 1u];
    double dx = d->xy[2 * s] - px, dy = d->xy[2 * s + 1] - py;
    ang[i] = atan2(dy, dx);
    shortest = fmin(shortest, hypot(dx, dy));
  }
  int run = 0;
  for (size_t n = 1; n <= k; ++n) { /* sector i lies clockwise from edge i to edge i+1 */
    size_t i = (start + n) % k, j = i, nf = 0;
    if (!tbld__arr_covered(A, d->hface[hs[i]])) continue;
    while (tbld__arr_covered(A, d->hface[hs[j % k]])) faces[nf++] = A->bid[d->hface[hs[j % k]]], ++j;
    n += nf - 1;
    if (run++ == 0) continue;
    double sweep = fmod(ang[i] - ang[j % k] + 4 * TBLD_PI, 2 * TBLD_PI);
    if (sweep <= 0) sweep = 2 * TBLD_PI;
    double mid = ang[i] - 0.5 * sweep, r = fmin(1e-3, 0.01 * shortest);
    if (!add_copy(V, v, faces, nf, px + r * cos(mid), py + r * sin(mid))) return 0;
  }
  return 1;
}

int tbld__overlay_corner_copies(const tbld__arr_cover *A, tbld__vcopies *V) {
  const tbld_shim_dcel *d = &A->d;
  size_t maxk = max_degree(d);
  uint32_t *faces = tbld__malloc(maxk + 1, sizeof *faces);
  double *ang = tbld__malloc(maxk + 1, sizeof *ang);
  V->head = tbld__malloc(d->nv + 1, sizeof *V->head);
  int ok = faces && ang && V->head && tbld__grow((void **)&V->xy, &V->capxy, 2 * d->nv + 2, sizeof *V->xy);
  if (ok) {
    memcpy(V->xy, d->xy, 2 * d->nv * sizeof *V->xy);
    V->nxy = 2 * d->nv;
    for (size_t v = 0; v < d->nv; v++) V->head[v] = -1;
  }
  for (uint32_t v = 0; ok && v < d->nv; v++) ok = vertex_copies(A, V, v, faces, ang);
  free(faces), free(ang);
  return ok;
}
