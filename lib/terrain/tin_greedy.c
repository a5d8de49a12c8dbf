/* Adaptive grid TIN: greedy insertion of the worst sample into a Delaunay triangulation (a true bound). */
#include <math.h>
#include <pthread.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "terrain_internal.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

typedef struct gpoint {
  int32_t x, y;
  double z;
} gpoint;

/* A triangle's worst sample: its height (for the plane) and place, so inserting it reads no other array. */
typedef struct gcand {
  double z;
  int32_t x, y;
} gcand;

/* A heap entry; stale when the slot's version moved on since it was pushed (lazy deletion). */
typedef struct hentry {
  double err;
  int32_t t;
  uint32_t ver;
} hentry;

/* Triangles live in slots; halfedge 3t+k runs from V[3t+k] to V[3t+(k+1)%3]; H is its twin or -1. */
typedef struct greedy {
  size_t nx, ny;
  const double *zf; /* heights used for the planes (finite everywhere) */
  double *ze;       /* heights the error is measured against: NaN = not measured, +INF = must be inserted */
  double thr;       /* a triangle whose worst sample is above this is refined */
  int wide;         /* coordinates too large for the 64-bit in-circle test */
  int avx2;         /* the CPU has AVX2: rasterise four samples at a time */
  /* points: lattice position and plane height together, one cache line per lookup */
  gpoint *P;
  uint32_t *ps;
  size_t np, cap_p;
  /* triangle slots */
  uint32_t *V;
  int32_t *H;
  gcand *cand;
  uint32_t *ver; /* bumped whenever the slot changes */
  size_t nslot, cap_t; /* slots are never freed: an insertion only adds triangles */
  /* max-heap by error, with stale entries skipped when popped */
  hentry *heap;
  size_t nheap, cap_h;
  /* slots to rasterise after an insertion (no repeats), and the flip stack */
  int32_t *pend, *stk;
  size_t npend, nstk;
} greedy;

static int grow_tris(greedy *g, size_t need) {
  void **const p[] = {(void **)&g->V, (void **)&g->H, (void **)&g->cand, (void **)&g->ver, (void **)&g->pend,
                      (void **)&g->stk};
  const size_t elem[] = {3 * sizeof(uint32_t), 3 * sizeof(int32_t), sizeof(gcand), sizeof(uint32_t), sizeof(int32_t),
                         3 * sizeof(int32_t)};
  return tbld__grow_arrays(&g->cap_t, need, p, elem, 6);
}

static int grow_points(greedy *g) {
  void **const p[] = {(void **)&g->P, (void **)&g->ps};
  const size_t elem[] = {sizeof(gpoint), sizeof(uint32_t)};
  return tbld__grow_arrays(&g->cap_p, g->np + 1, p, elem, 2);
}

/* ---- heap ---- */

static int heap_push(greedy *g, int32_t t, double e) {
  if (!tbld__grow((void **)&g->heap, &g->cap_h, g->nheap + 1, sizeof(hentry))) return 0;
  hentry h = {e, t, g->ver[t]};
  size_t i = g->nheap++;
  while (i > 0) {
    size_t p = (i - 1) / 2;
    if (g->heap[p].err >= e) break;
    g->heap[i] = g->heap[p];
    i = p;
  }
  g->heap[i] = h;
  return 1;
}

static void heap_pop(greedy *g) {
  hentry h = g->heap[--g->nheap];
  size_t i = 0, n = g->nheap;
  for (;;) {
    size_t c = 2 * i + 1;
    if (c >= n) break;
    if (c + 1 < n && g->heap[c + 1].err > g->heap[c].err) c++;
    if (g->heap[c].err <= h.err) break;
    g->heap[i] = g->heap[c];
    i = c;
  }
  if (n) g->heap[i] = h;
}

/* Drops stale entries from the top; returns 0 when the heap is empty. */
static int heap_top(greedy *g) {
  while (g->nheap && g->heap[0].ver != g->ver[g->heap[0].t]) heap_pop(g);
  return g->nheap != 0;
}

/* ---- geometry ---- */

static inline int64_t floordiv(int64_t a, int64_t b) { /* b > 0 */
  int64_t q = a / b;
  return (a % b != 0 && a < 0) ? q - 1 : q;
}

/* True if d lies strictly inside the circle through the CCW triangle a, b, c (exact). */
static int incircle(const greedy *g, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  const gpoint *A = g->P + a, *B = g->P + b, *C = g->P + c, *D = g->P + d;
  int64_t adx = A->x - D->x, ady = A->y - D->y;
  int64_t bdx = B->x - D->x, bdy = B->y - D->y;
  int64_t cdx = C->x - D->x, cdy = C->y - D->y;
  int64_t ad2 = adx * adx + ady * ady, bd2 = bdx * bdx + bdy * bdy, cd2 = cdx * cdx + cdy * cdy;
  if (!g->wide) return adx * (bdy * cd2 - cdy * bd2) - ady * (bdx * cd2 - cdx * bd2) + ad2 * (bdx * cdy - bdy * cdx) > 0;
  __extension__ typedef __int128 i128;
  i128 det = (i128)adx * ((i128)bdy * cd2 - (i128)cdy * bd2) - (i128)ady * ((i128)bdx * cd2 - (i128)cdx * bd2) +
             (i128)ad2 * ((i128)bdx * cdy - (i128)bdy * cdx);
  return det > 0;
}

/* One edge's bound on the rows of a triangle, stepped exactly: F = floor(ex * (y - Y) / E). */
typedef struct edge {
  int64_t X, F, rem, q, r0, E;
} edge;

static inline void step(edge *e) {
  e->F += e->q;
  e->rem += e->r0;
  int64_t carry = e->rem >= e->E;
  e->F += carry;
  e->rem -= carry * e->E;
}

/* Rows of samples are read a vector at a time past their end: the error arrays have ZPAD samples (NaN) more. */
#define ZPAD 4

/* |z[k] - (base + A*k)| for k < n, computed the same way by span_over and span_find (vector lanes; the lanes
 * past n see NaN) so the maximum is found again bit for bit; NaN samples never count. span_over returns 1 and
 * the maximum in *m when it is above best, else 0 (the maximum is not reduced then). */
static inline int span_over(const double *z, int64_t n, double base, double A, double best, double *m) {
#ifdef __SSE2__
  const __m128d sign = _mm_set1_pd(-0.0), va = _mm_set1_pd(A), vb = _mm_set1_pd(base), two = _mm_set1_pd(2.0);
  __m128d vk = _mm_set_pd(1.0, 0.0), acc = _mm_setzero_pd();
  int64_t k = 0;
  for (; k + 2 <= n; k += 2, vk = _mm_add_pd(vk, two))
    acc = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(z + k), _mm_add_pd(vb, _mm_mul_pd(va, vk)))), acc);
  if (k < n) /* the last odd sample, with a NaN in the other lane */
    acc = _mm_max_pd(_mm_andnot_pd(sign, _mm_sub_pd(_mm_set_pd(NAN, z[k]), _mm_add_pd(vb, _mm_mul_pd(va, vk)))), acc);
  if (!_mm_movemask_pd(_mm_cmpgt_pd(acc, _mm_set1_pd(best)))) return 0;
  acc = _mm_max_pd(acc, _mm_unpackhi_pd(acc, acc));
  *m = _mm_cvtsd_f64(acc);
  return 1;
#else
  double w = 0.0;
  for (int64_t k = 0; k < n; k++) {
    double e = fabs(z[k] - (base + A * (double)k));
    if (e > w) w = e;
  }
  *m = w;
  return w > best;
#endif
}

static inline int64_t span_find(const double *z, int64_t n, double base, double A, double m) {
#ifdef __SSE2__
  const __m128d sign = _mm_set1_pd(-0.0), va = _mm_set1_pd(A), vb = _mm_set1_pd(base), two = _mm_set1_pd(2.0);
  const __m128d vm = _mm_set1_pd(m);
  __m128d vk = _mm_set_pd(1.0, 0.0);
  int64_t k = 0;
  for (; k + 2 <= n; k += 2, vk = _mm_add_pd(vk, two)) {
    __m128d e = _mm_andnot_pd(sign, _mm_sub_pd(_mm_loadu_pd(z + k), _mm_add_pd(vb, _mm_mul_pd(va, vk))));
    int hit = _mm_movemask_pd(_mm_cmpeq_pd(e, vm));
    if (hit) return k + (hit & 1 ? 0 : 1);
  }
  return k;
#else
  for (int64_t k = 0; k < n; k++)
    if (fabs(z[k] - (base + A * (double)k)) == m) return k;
  return n - 1;
#endif
}

#if defined(__GNUC__) && defined(__x86_64__)
#define TBLD_GREEDY_AVX2 1
#include <immintrin.h>

/* The same four lanes at a time, on CPUs with AVX2 (chosen at run time): base + A*k is one multiply and one
 * add in every lane as above (no fused multiply-add), so both versions find the same sample. */
__attribute__((target("avx2"))) static inline __m256d lanes_avx2(const double *z, int64_t k, int64_t n, __m256d vk,
                                                                 __m256d va, __m256d vb) {
  __m256d zz = _mm256_loadu_pd(z + k);
  if (k + 4 > n) { /* lanes past the end: NaN */
    __m256i past = _mm256_cmpgt_epi64(_mm256_set_epi64x(3, 2, 1, 0), _mm256_set1_epi64x(n - k - 1));
    zz = _mm256_blendv_pd(zz, _mm256_set1_pd(NAN), _mm256_castsi256_pd(past));
  }
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), _mm256_sub_pd(zz, _mm256_add_pd(vb, _mm256_mul_pd(va, vk))));
}

__attribute__((target("avx2"))) static inline int span_over_avx2(const double *z, int64_t n, double base, double A,
                                                                double best, double *m) {
  const __m256d va = _mm256_set1_pd(A), vb = _mm256_set1_pd(base), four = _mm256_set1_pd(4.0);
  __m256d vk = _mm256_set_pd(3.0, 2.0, 1.0, 0.0), acc = _mm256_setzero_pd();
  for (int64_t k = 0; k < n; k += 4, vk = _mm256_add_pd(vk, four))
    acc = _mm256_max_pd(lanes_avx2(z, k, n, vk, va, vb), acc);
  if (!_mm256_movemask_pd(_mm256_cmp_pd(acc, _mm256_set1_pd(best), _CMP_GT_OQ))) return 0;
  __m128d h = _mm_max_pd(_mm256_castpd256_pd128(acc), _mm256_extractf128_pd(acc, 1));
  *m = _mm_cvtsd_f64(_mm_max_pd(h, _mm_unpackhi_pd(h, h)));
  return 1;
}

__attribute__((target("avx2"))) static inline int64_t span_find_avx2(const double *z, int64_t n, double base,
                                                                     double A, double m) {
  const __m256d va = _mm256_set1_pd(A), vb = _mm256_set1_pd(base), four = _mm256_set1_pd(4.0);
  const __m256d vm = _mm256_set1_pd(m);
  __m256d vk = _mm256_set_pd(3.0, 2.0, 1.0, 0.0);
  for (int64_t k = 0; k < n; k += 4, vk = _mm256_add_pd(vk, four)) {
    int hit = _mm256_movemask_pd(_mm256_cmp_pd(lanes_avx2(z, k, n, vk, va, vb), vm, _CMP_EQ_OQ));
    if (hit) return k + __builtin_ctz((unsigned)hit);
  }
  return n - 1;
}
#endif

typedef int (*span_over_fn)(const double *z, int64_t n, double base, double A, double best, double *m);
typedef int64_t (*span_find_fn)(const double *z, int64_t n, double base, double A, double m);

/* Scans every sample in the closed triangle t and records its worst one; queues t if above the threshold.
 * Returns 0 when out of memory. Inlined into an SSE2 and an AVX2 version, each with its own span functions. */
static inline __attribute__((always_inline)) int rasterise_with(greedy *g, int32_t t, span_over_fn span_over_,
                                                                span_find_fn span_find_) {
  const uint32_t *v = g->V + 3 * (size_t)t;
  int64_t X[3], Y[3];
  double Z[3];
  for (int k = 0; k < 3; k++) {
    const gpoint *q = g->P + v[k];
    X[k] = q->x;
    Y[k] = q->y;
    Z[k] = q->z;
  }
  int64_t ux = X[1] - X[0], uy = Y[1] - Y[0], wx = X[2] - X[0], wy = Y[2] - Y[0];
  double det = (double)(ux * wy - uy * wx);
  double A = ((Z[1] - Z[0]) * (double)wy - (Z[2] - Z[0]) * (double)uy) / det;
  double B = ((Z[2] - Z[0]) * (double)ux - (Z[1] - Z[0]) * (double)wx) / det;
  int64_t ymin = Y[0], ymax = Y[0], xmin = X[0], xmax = X[0];
  for (int k = 1; k < 3; k++) {
    if (Y[k] < ymin) ymin = Y[k];
    if (Y[k] > ymax) ymax = Y[k];
    if (X[k] < xmin) xmin = X[k];
    if (X[k] > xmax) xmax = X[k];
  }
  /* Each sloped edge bounds x on every row: x <= X + F(y) (ey > 0) or x >= X - F(y) (ey < 0), with
   * F(y) = floor(ex * (y - Y) / |ey|) stepped exactly from row to row (no division per row). Horizontal
   * edges never cut a row of the triangle's own span. A triangle has one or two edges of each kind; a
   * single one is used twice, so the row loop has no branches on the kind. */
  edge lower[2], upper[2];
  int nl = 0, nu = 0;
  for (int k = 0; k < 3; k++) {
    int k2 = k == 2 ? 0 : k + 1;
    int64_t ex = X[k2] - X[k], ey = Y[k2] - Y[k];
    if (!ey) continue;
    edge e;
    e.X = X[k];
    e.E = ey > 0 ? ey : -ey;
    int64_t num = ex * (ymin - Y[k]);
    e.F = floordiv(num, e.E);
    e.rem = num - e.F * e.E;
    e.q = floordiv(ex, e.E);
    e.r0 = ex - e.q * e.E;
    if (ey > 0) upper[nu++] = e;
    else lower[nl++] = e;
  }
  if (nl == 1) lower[1] = lower[0];
  if (nu == 1) upper[1] = upper[0];
  const size_t nx = g->nx;
  double best = 0.0;
  int64_t by = -1, blo = 0, bhi = -1;
  for (int64_t y = ymin; y <= ymax; y++) {
    int64_t lo = xmin, hi = xmax, l0 = lower[0].X - lower[0].F, l1 = lower[1].X - lower[1].F;
    int64_t h0 = upper[0].X + upper[0].F, h1 = upper[1].X + upper[1].F;
    lo = l0 > lo ? l0 : lo, lo = l1 > lo ? l1 : lo;
    hi = h0 < hi ? h0 : hi, hi = h1 < hi ? h1 : hi;
    step(lower), step(lower + 1), step(upper), step(upper + 1);
    if (lo > hi) continue;
    double base = Z[0] + B * (double)(y - Y[0]) + A * (double)(lo - X[0]);
    double m;
    if (span_over_(g->ze + (size_t)y * nx + lo, hi - lo + 1, base, A, best, &m)) best = m, by = y, blo = lo, bhi = hi;
  }
  gcand c = {0.0, 0, 0};
  if (by >= 0) { /* the worst sample: in the row that holds it, the one reproducing the same maximum */
    double base = Z[0] + B * (double)(by - Y[0]) + A * (double)(blo - X[0]);
    c.x = (int32_t)(blo + span_find_(g->ze + (size_t)by * nx + blo, bhi - blo + 1, base, A, best)), c.y = (int32_t)by;
    c.z = g->ze[(size_t)by * nx + (size_t)c.x]; /* in the cache now; the same as zf but where forced (+INF) */
    if (isinf(c.z)) c.z = g->zf[(size_t)by * nx + (size_t)c.x];
  }
  g->cand[t] = c;
  return best > g->thr ? heap_push(g, t, best) : 1;
}

static int rasterise_sse2(greedy *g, int32_t t) { return rasterise_with(g, t, span_over, span_find); }
#ifdef TBLD_GREEDY_AVX2
__attribute__((target("avx2"))) static int rasterise_avx2(greedy *g, int32_t t) {
  return rasterise_with(g, t, span_over_avx2, span_find_avx2);
}
#endif

static int rasterise(greedy *g, int32_t t) {
#ifdef TBLD_GREEDY_AVX2
  if (g->avx2) return rasterise_avx2(g, t);
#endif
  return rasterise_sse2(g, t);
}

/* Marks slot t as changed in this insertion: out of the heap, to be rasterised again. */
static void touch(greedy *g, int32_t t) {
  g->ver[t]++;
  for (size_t i = 0; i < g->npend; i++) /* a handful per insertion */
    if (g->pend[i] == t) return;
  g->pend[g->npend++] = t;
}

static int32_t new_slot(greedy *g) {
  int32_t t = (int32_t)g->nslot++;
  g->ver[t] = 0;
  return t;
}

static inline void link(greedy *g, int32_t e, int32_t twin) {
  g->H[e] = twin;
  if (twin >= 0) g->H[twin] = e;
}

static void set_tri(greedy *g, int32_t t, uint32_t a, uint32_t b, uint32_t c) {
  g->V[3 * t] = a;
  g->V[3 * t + 1] = b;
  g->V[3 * t + 2] = c;
  touch(g, t);
}

static inline int32_t nxt(int32_t e) { return e % 3 == 2 ? e - 2 : e + 1; }
static inline int32_t prv(int32_t e) { return e % 3 == 0 ? e + 2 : e - 1; }

/* Restores the Delaunay property around the new point: each stacked halfedge has it as opposite vertex. */
static void legalise(greedy *g) {
  while (g->nstk) {
    int32_t a = g->stk[--g->nstk];
    int32_t b = g->H[a];
    if (b < 0) continue;
    int32_t al = nxt(a), ar = prv(a), bl = prv(b), br = nxt(b);
    uint32_t p0 = g->V[ar], pr = g->V[a], pl = g->V[al], p1 = g->V[bl];
    if (!incircle(g, p0, pr, pl, p1)) continue;
    int32_t hal = g->H[al], har = g->H[ar], hbl = g->H[bl], hbr = g->H[br];
    int32_t ta = a / 3, tb = b / 3, a0 = 3 * ta, b0 = 3 * tb;
    set_tri(g, ta, p0, p1, pl);
    set_tri(g, tb, p1, p0, pr);
    link(g, a0, b0);
    link(g, a0 + 1, hbl);
    link(g, a0 + 2, hal);
    link(g, b0 + 1, har);
    link(g, b0 + 2, hbr);
    g->stk[g->nstk++] = a0 + 1;
    g->stk[g->nstk++] = b0 + 2;
  }
}

static inline int on_line(const greedy *g, uint32_t a, uint32_t b, int64_t x, int64_t y) {
  const gpoint *A = g->P + a, *B = g->P + b;
  return ((int64_t)B->x - A->x) * (y - A->y) == ((int64_t)B->y - A->y) * (x - A->x);
}

static uint32_t add_point(greedy *g, gcand c) {
  uint32_t p = (uint32_t)g->np++;
  size_t s = (size_t)c.y * g->nx + (size_t)c.x;
  g->P[p].x = c.x;
  g->P[p].y = c.y;
  g->P[p].z = c.z;
  g->ps[p] = (uint32_t)s;
  g->ze[s] = NAN; /* a vertex has no error and is never a candidate again */
  return p;
}

/* Inserts the candidate of slot t (inside it or on one of its edges). */
static int insert(greedy *g, int32_t t) {
  uint32_t p = add_point(g, g->cand[t]);
  int64_t x = g->P[p].x, y = g->P[p].y;
  int32_t e = -1;
  for (int k = 0; k < 3; k++)
    if (on_line(g, g->V[3 * t + k], g->V[3 * t + (k + 1) % 3], x, y)) e = 3 * t + k;
  g->npend = 0;
  if (e < 0) { /* split into three */
    uint32_t A = g->V[3 * t], B = g->V[3 * t + 1], C = g->V[3 * t + 2];
    int32_t h0 = g->H[3 * t], h1 = g->H[3 * t + 1], h2 = g->H[3 * t + 2];
    int32_t t1 = new_slot(g), t2 = new_slot(g);
    set_tri(g, t, A, B, p);
    set_tri(g, t1, B, C, p);
    set_tri(g, t2, C, A, p);
    link(g, 3 * t, h0);
    link(g, 3 * t1, h1);
    link(g, 3 * t2, h2);
    link(g, 3 * t + 1, 3 * t1 + 2);
    link(g, 3 * t1 + 1, 3 * t2 + 2);
    link(g, 3 * t2 + 1, 3 * t + 2);
    g->stk[g->nstk++] = 3 * t;
    g->stk[g->nstk++] = 3 * t1;
    g->stk[g->nstk++] = 3 * t2;
  } else { /* on edge e = pr->pl, opposite p0; its twin b (if any) has opposite p1 */
    int32_t al = nxt(e), ar = prv(e), b = g->H[e];
    uint32_t p0 = g->V[ar], pr = g->V[e], pl = g->V[al];
    int32_t hal = g->H[al], har = g->H[ar];
    if (b < 0) {
      int32_t u = new_slot(g);
      set_tri(g, t, p0, pr, p);
      set_tri(g, u, pl, p0, p);
      link(g, 3 * t, har);
      link(g, 3 * u, hal);
      g->H[3 * t + 1] = -1;
      g->H[3 * u + 2] = -1;
      link(g, 3 * t + 2, 3 * u + 1);
      g->stk[g->nstk++] = 3 * t;
      g->stk[g->nstk++] = 3 * u;
    } else {
      int32_t s = b / 3, bl = prv(b), br = nxt(b);
      uint32_t p1 = g->V[bl];
      int32_t hbl = g->H[bl], hbr = g->H[br];
      int32_t u = new_slot(g), w = new_slot(g);
      set_tri(g, t, p0, pr, p);
      set_tri(g, s, pr, p1, p);
      set_tri(g, u, p1, pl, p);
      set_tri(g, w, pl, p0, p);
      link(g, 3 * t, har);
      link(g, 3 * s, hbr);
      link(g, 3 * u, hbl);
      link(g, 3 * w, hal);
      link(g, 3 * t + 1, 3 * s + 2);
      link(g, 3 * s + 1, 3 * u + 2);
      link(g, 3 * u + 1, 3 * w + 2);
      link(g, 3 * w + 1, 3 * t + 2);
      g->stk[g->nstk++] = 3 * t;
      g->stk[g->nstk++] = 3 * s;
      g->stk[g->nstk++] = 3 * u;
      g->stk[g->nstk++] = 3 * w;
    }
  }
  legalise(g);
  for (size_t i = 0; i < g->npend; i++)
    if (!rasterise(g, g->pend[i])) return 0;
  return 1;
}

static void greedy_free(greedy *g) {
  free(g->P), free(g->ps);
  free(g->V), free(g->H), free(g->cand), free(g->ver);
  free(g->heap), free(g->pend), free(g->stk);
}

/* Sample roles: NaN outside the valid cells, +INF on the border between valid and void cells. */
static int prepare_errors(const tbld__lattice *L, double *ze, size_t *nforced) {
  size_t nx = L->nx, ny = L->ny;
  memcpy(ze, L->z, nx * ny * sizeof(double));
  *nforced = 0;
  if (!L->cell_ok) return TBLD_OK;
  for (size_t j = 0; j < ny; j++)
    for (size_t i = 0; i < nx; i++) {
      int ok = 0, bad = 0;
      for (int dj = -1; dj <= 0; dj++)
        for (int di = -1; di <= 0; di++) {
          if ((i == 0 && di < 0) || (j == 0 && dj < 0) || i + (size_t)di >= nx - 1 || j + (size_t)dj >= ny - 1)
            continue;
          if (L->cell_ok[(j + (size_t)dj) * (nx - 1) + i + (size_t)di]) ok = 1;
          else bad = 1;
        }
      double *e = ze + j * nx + i;
      if (!ok) *e = NAN;
      else if (bad) *e = INFINITY, (*nforced)++;
    }
  return TBLD_OK;
}

/* Strips side by side share their border columns: those columns' vertices are chosen first, by splitting
 * each until its samples are within the bound of the segment over them, and are the only ones the strips put
 * there; each strip is then triangulated greedily on its own, the strips shared out between the threads. A
 * grid is cut into strips at least PIECE_COLUMNS wide, MAX_PIECES at most (on two cores, 4 or 8 strips were
 * slower than 2 on Fuji and no faster on Rainier). */
#define PIECE_COLUMNS 256
#define MAX_PIECES 2

typedef struct tile tile;

/* What the strips share while they run (each a job of tbld__parallel): whether to stop, and how far each is. */
typedef struct {
  pthread_mutex_t lock;
  int stop;
  size_t n;
  double done[MAX_PIECES];
  tile *P;
  tbld_context *ctx; /* the caller's: progress goes there from the caller's thread only */
  pthread_t caller;
} tile_sync;

/* One strip: columns c0 .. c0 + nx - 1 of the lattice, its own heights and errors, its triangulation. */
struct tile {
  greedy g;
  size_t c0;
  double *zf, *ze;
  size_t max_triangles;
  tbld_context *ctx; /* the caller's, for progress; NULL on a helper thread */
  tile_sync *sync;
  int me, rc;
};

/* The first two triangles over the piece's corners, rasterised. */
static int greedy_start(greedy *g) {
  size_t nx = g->nx, ny = g->ny;
  if (!grow_tris(g, 1024)) return 0;
  uint32_t corner[4] = {0, (uint32_t)(nx - 1), (uint32_t)((ny - 1) * nx), (uint32_t)(ny * nx - 1)};
  uint32_t q[4];
  for (int k = 0; k < 4; k++) {
    if (!grow_points(g)) return 0;
    q[k] = add_point(g, (gcand){g->zf[corner[k]], (int32_t)(corner[k] % nx), (int32_t)(corner[k] / nx)});
  }
  int32_t t0 = new_slot(g), t1 = new_slot(g);
  set_tri(g, t0, q[0], q[1], q[2]); /* the NW-SE diagonal first */
  set_tri(g, t1, q[1], q[3], q[2]);
  g->H[0] = g->H[2] = g->H[3] = g->H[4] = -1;
  link(g, 1, 5);
  for (size_t i = 0; i < g->npend; i++)
    if (!rasterise(g, g->pend[i])) return 0;
  return 1;
}

/* Progress of a strip; with the caller's context, the mean over the strips goes to its callback, and a
 * cancellation there (or an error in any strip) stops them all. */
static int tile_progress(tile *T, double f) {
  tile_sync *S = T->sync;
  if (!S) return tbld__progress(T->ctx, f);
  pthread_mutex_lock(&S->lock);
  S->done[T->me] = f;
  double mean = 0;
  for (size_t k = 0; k < S->n; k++) mean += S->done[k] / (double)S->n;
  int stop = S->stop;
  pthread_mutex_unlock(&S->lock);
  if (stop) return TBLD_ECANCELED;
  int rc = T->ctx ? tbld__progress(T->ctx, mean) : TBLD_OK;
  if (rc != TBLD_OK) {
    pthread_mutex_lock(&S->lock);
    S->stop = 1;
    pthread_mutex_unlock(&S->lock);
  }
  return rc;
}

/* Greedy insertion over one strip until its worst sample is within the bound (or the budget is spent). */
static void tile_run(tile *T) {
  greedy *g = &T->g;
  T->rc = TBLD_ENOMEM;
  if (!greedy_start(g)) goto out;
  size_t steps = 0;
  while (heap_top(g)) {
    int32_t t = g->heap[0].t;
    if (T->max_triangles && g->nslot >= T->max_triangles && !isinf(g->heap[0].err)) break;
    heap_pop(g);
    if (g->nheap) { /* most often the next to go: its slot on the way to the cache meanwhile */
      int32_t u = g->heap[0].t;
      __builtin_prefetch(g->ver + u), __builtin_prefetch(g->cand + u);
      __builtin_prefetch(g->V + 3 * (size_t)u), __builtin_prefetch(g->H + 3 * (size_t)u);
    }
    if (!grow_points(g) || !grow_tris(g, g->nslot + 4) || !insert(g, t)) goto out;
    if ((++steps & 8191) == 0) {
      double top = heap_top(g) ? g->heap[0].err : g->thr;
      if ((T->rc = tile_progress(T, isinf(top) ? 0.0 : fmin(1.0, g->thr / top))) != TBLD_OK) return;
    }
  }
  T->rc = TBLD_OK;
out:
  if (T->rc == TBLD_OK) T->rc = tile_progress(T, 1.0); /* done: a cancellation now still counts */
  if (T->rc != TBLD_OK && T->sync) { /* the others need not go on */
    pthread_mutex_lock(&T->sync->lock);
    T->sync->stop = 1;
    pthread_mutex_unlock(&T->sync->lock);
  }
}

/* Strip k, one job of tbld__parallel: progress goes to the caller's context from the caller's thread only; a
 * strip not begun when the others stopped is left (ECANCELED: another one holds the cause). */
static int strip_job(tbld_context *wctx, size_t k, void *u) {
  (void)wctx;
  tile_sync *S = u;
  pthread_mutex_lock(&S->lock);
  int stop = S->stop;
  pthread_mutex_unlock(&S->lock);
  if (stop) {
    S->P[k].rc = TBLD_ECANCELED;
    return TBLD_OK;
  }
  S->P[k].ctx = pthread_equal(pthread_self(), S->caller) ? S->ctx : NULL;
  tile_run(S->P + k);
  return TBLD_OK;
}

/* The vertices of the shared column c: its ends and forced samples, then splits at the worst sample of each
 * segment until every measured sample is within thr of the segment over it. Marks them +INF in ze (inserted
 * first by the strips on both sides) and the other samples of the column NaN (never candidates). */
static int seam(size_t nx, size_t ny, size_t c, const double *zf, double *ze, double thr) {
  uint8_t *keep = tbld__calloc(ny, 1);
  size_t *stk = tbld__malloc(2 * ny + 2, sizeof(size_t));
  if (!keep || !stk) {
    free(keep), free(stk);
    return 0;
  }
  keep[0] = keep[ny - 1] = 1;
  for (size_t j = 0; j < ny; j++) keep[j] |= isinf(ze[j * nx + c]);
  size_t sp = 0;
  for (size_t j = 0, last = 0; j < ny; j++)
    if (keep[j] && j > last) stk[sp++] = last, stk[sp++] = j, last = j;
  while (sp) {
    size_t b = stk[--sp], a = stk[--sp], worst = a;
    double za = zf[a * nx + c], zb = zf[b * nx + c], e = thr;
    for (size_t j = a + 1; j < b; j++) {
      double m = fabs(ze[j * nx + c] - (za + (zb - za) * (double)(j - a) / (double)(b - a)));
      if (m > e) e = m, worst = j; /* NaN (not measured) never is */
    }
    if (worst == a) continue;
    keep[worst] = 1;
    stk[sp++] = a, stk[sp++] = worst, stk[sp++] = worst, stk[sp++] = b;
  }
  for (size_t j = 0; j < ny; j++) ze[j * nx + c] = keep[j] ? INFINITY : NAN;
  free(keep), free(stk);
  return 1;
}

/* Copies columns c0 .. c0 + w - 1 of an nx-wide array. */
static double *columns(const double *z, size_t nx, size_t ny, size_t c0, size_t w) {
  double *q = tbld__malloc(w * ny + ZPAD, sizeof(double)); /* ZPAD: for the error arrays */
  for (size_t j = 0; q && j < ny; j++) memcpy(q + j * w, z + j * nx + c0, w * sizeof(double));
  for (size_t k = 0; q && k < ZPAD; k++) q[w * ny + k] = NAN;
  return q;
}

/* The columns that cut the grid into n strips of equal work: where the summed curvature (second differences),
 * which the density of a TIN within a bound follows, reaches k/n; each strip at least half the even width.
 * cut[0] = 0, cut[n] = nx - 1. */
static void strip_columns(const double *z, size_t nx, size_t ny, size_t n, size_t *cut) {
  double *r = tbld__calloc(nx, sizeof(double)), total = 0, acc = 0;
  for (size_t j = 1; r && j + 1 < ny; j++)
    for (size_t i = 1; i + 1 < nx; i++) {
      const double *q = z + j * nx + i;
      r[i] += fabs(q[-1] - 2 * q[0] + q[1]) + fabs(q[-(ptrdiff_t)nx] - 2 * q[0] + q[nx]);
    }
  for (size_t i = 0; r && i < nx; i++) total += r[i];
  int even = !r || !(total > 0) || !isfinite(total);
  size_t w = (nx - 1) / n, k = 1;
  cut[0] = 0, cut[n] = nx - 1;
  for (size_t i = 0; i < nx && k < n; i++) {
    if (!even) acc += r[i];
    if (even ? i >= k * w : acc >= total * (double)k / (double)n) cut[k++] = i;
  }
  while (k < n) cut[k] = k * w, k++;
  for (k = 1; k < n; k++) { /* each strip at least w / 2 wide, on both sides */
    size_t lo = cut[k - 1] + w / 2, hi = nx - 1 - (n - k) * (w / 2);
    cut[k] = cut[k] < lo ? lo : cut[k] > hi ? hi : cut[k];
  }
  free(r);
}

/* The triangles inside valid cells of the strips (each lies entirely on one side of the void borders), over
 * the points of each strip in turn, those on its west column being the previous strip's east ones. */
static int collect(const tbld__lattice *L, const tile *P, size_t npiece, tbld__lattice_tin *out) {
  size_t nx = L->nx, most = 0;
  for (size_t k = 0; k < npiece; k++) most = P[k].g.np > most ? P[k].g.np : most;
  uint32_t *east = tbld__malloc(L->ny, sizeof(uint32_t)), *rm = tbld__malloc(most + 1, sizeof(uint32_t));
  if (!east || !rm) { /* per row: the point on the previous strip's east column; per point of a strip: its number */
    free(east), free(rm);
    return 0;
  }
  out->npt = out->ntri = 0;
  for (size_t k = 0; k < npiece; k++) {
    const greedy *g = &P[k].g;
    for (size_t p = 0; p < g->np; p++) {
      const gpoint *q = g->P + p;
      if (k && q->x == 0) rm[p] = east[q->y];
      else rm[p] = (uint32_t)out->npt, out->pt[out->npt++] = (uint32_t)((size_t)q->y * nx + P[k].c0 + (size_t)q->x);
    }
    for (size_t p = 0; p < g->np; p++)
      if ((size_t)g->P[p].x == g->nx - 1) east[g->P[p].y] = rm[p];
    for (size_t t = 0; t < g->nslot; t++) {
      const uint32_t *v = g->V + 3 * t;
      if (L->cell_ok) {
        size_t cx = P[k].c0 + (size_t)(g->P[v[0]].x + g->P[v[1]].x + g->P[v[2]].x) / 3;
        size_t cy = (size_t)(g->P[v[0]].y + g->P[v[1]].y + g->P[v[2]].y) / 3;
        if (!L->cell_ok[cy * (nx - 1) + cx]) continue;
      }
      uint32_t *o = out->tri + 3 * out->ntri++;
      for (int c = 0; c < 3; c++) o[c] = rm[v[c]];
    }
  }
  free(east), free(rm);
  return 1;
}

int tbld__greedy_tin(tbld_context *ctx, const tbld__lattice *L, double max_error, size_t max_triangles,
                     int keep_border, tbld__lattice_tin *out) {
  memset(out, 0, sizeof *out);
  size_t nx = L->nx, ny = L->ny, n = nx * ny, npiece = 1, cut[MAX_PIECES + 1];
  tile P[MAX_PIECES];
  memset(P, 0, sizeof P);
  tile_sync S;
  memset(&S, 0, sizeof S);
  double *zf = tbld__malloc(n, sizeof(double)), *ze = tbld__malloc(n + ZPAD, sizeof(double));
  int rc = TBLD_ENOMEM, sync = 0;
  if (!zf || !ze) goto done;
  memcpy(zf, L->z, n * sizeof(double));
  double zlo = INFINITY, zhi = -INFINITY;
  for (size_t i = 0; i < n; i++) { /* NaN compares false */
    if (zf[i] < zlo) zlo = zf[i];
    if (zf[i] > zhi) zhi = zf[i];
  }
  if (L->nvoid && (rc = tbld__fill_voids(ctx, zf, nx, ny)) != TBLD_OK) goto done;
  size_t nforced;
  prepare_errors(L, ze, &nforced);
  for (size_t i = 0; keep_border && i < n; i++) { /* the sides whole: a tile's seams, the same in its neighbour */
    size_t c = i % nx, r = i / nx;
    if ((c == 0 || c == nx - 1 || r == 0 || r == ny - 1) && !isnan(ze[i]) && !isinf(ze[i])) ze[i] = INFINITY, nforced++;
  }
  for (size_t k = 0; k < ZPAD; k++) ze[n + k] = NAN;
  /* A sample exactly at max_error is within the bound; the floor keeps rounding noise from being refined. */
  double floor_err = 1e-9 * (zhi - zlo > 1.0 ? zhi - zlo : 1.0), thr = fmax(max_error, floor_err);
  /* strips unless a budget is set (it is one greedy order over the whole grid) */
  if (!max_triangles && ny >= 2) npiece = nx / PIECE_COLUMNS;
  npiece = npiece < 1 ? 1 : npiece > MAX_PIECES ? MAX_PIECES : npiece;
  cut[0] = 0, cut[1] = nx - 1;
  if (npiece > 1) strip_columns(zf, nx, ny, npiece, cut);
  for (size_t k = 1; k < npiece; k++)
    if (!seam(nx, ny, cut[k], zf, ze, thr)) goto nomem;
  for (size_t k = 0; k < npiece; k++) {
    tile *T = P + k;
    size_t w = cut[k + 1] - cut[k] + 1;
    T->c0 = cut[k];
    T->zf = npiece == 1 ? zf : columns(zf, nx, ny, T->c0, w);
    T->ze = npiece == 1 ? ze : columns(ze, nx, ny, T->c0, w);
    if (!T->zf || !T->ze) goto nomem;
    T->g.nx = w, T->g.ny = ny, T->g.zf = T->zf, T->g.ze = T->ze, T->g.thr = thr;
    T->g.wide = w > 29000 || ny > 29000;
#ifdef TBLD_GREEDY_AVX2
    T->g.avx2 = __builtin_cpu_supports("avx2") && !ctx->test.no_avx2; /* the tests compare both */
#endif
    T->max_triangles = max_triangles, T->me = (int)k, T->sync = npiece > 1 ? &S : NULL;
  }
  if (npiece == 1) {
    P[0].ctx = ctx;
    tile_run(P);
  } else {
    if (pthread_mutex_init(&S.lock, NULL) != 0) goto nomem;
    sync = 1, S.n = npiece, S.P = P, S.ctx = ctx, S.caller = pthread_self();
    if (tbld__parallel(ctx, npiece, strip_job, &S) != TBLD_OK) goto nomem; /* it fails only to start */
  }
  for (size_t k = 0; k < npiece; k++) /* out of memory in any strip; else a cancellation (ctx has it) */
    if (P[k].rc == TBLD_ENOMEM) goto nomem;
  for (size_t k = 0; k < npiece; k++)
    if (P[k].rc != TBLD_OK) {
      rc = P[k].rc;
      goto done;
    }
  size_t nslot = 0, np = 0;
  for (size_t k = 0; k < npiece; k++) nslot += P[k].g.nslot, np += P[k].g.np;
  out->tri = tbld__malloc(3 * nslot + 1, sizeof(uint32_t));
  out->pt = tbld__malloc(np + 1, sizeof(uint32_t));
  if (!out->tri || !out->pt || !collect(L, P, npiece, out)) goto nomem;
  tbld__log(ctx, TBLD_LOG_DEBUG, "adaptive terrain: %zu points (%zu on void borders), %zu triangles kept of %zu, "
            "%zu strip(s)", out->npt, nforced, out->ntri, nslot, npiece);
  rc = TBLD_OK;
  goto done;
nomem:
  rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory in the adaptive triangulation of a %zu x %zu grid", nx, ny);
done:
  if (rc != TBLD_OK) {
    free(out->tri), free(out->pt);
    memset(out, 0, sizeof *out);
  }
  for (size_t k = 0; k < MAX_PIECES; k++) {
    greedy_free(&P[k].g);
    if (P[k].zf != zf) free(P[k].zf);
    if (P[k].ze != ze) free(P[k].ze);
  }
  if (sync) pthread_mutex_destroy(&S.lock);
  free(zf);
  free(ze);
  return rc;
}
