/* Ordinary kriging of scattered points onto a grid: the empirical semivariogram at the neighbourhood scale,
 * the best of three models fitted by weighted least squares, and a kriging system per sample over the nearest
 * points of each quadrant (solved by Gaussian elimination; inverse distance where it is singular). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "kriging.h"

#define MAXK 8 /* points per quadrant at most */

/* A bucket grid over the data points. */
typedef struct {
  const double *xy, *z;
  size_t n;
  double x0, y0, cell;
  long nx, ny;
  size_t *start;
  uint32_t *items;
} buckets;

static int buckets_build(buckets *b, const double *xy, const double *z, size_t n) {
  memset(b, 0, sizeof *b);
  b->xy = xy, b->z = z, b->n = n;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (size_t i = 0; i < n; i++)
    for (int a = 0; a < 2; a++) lo[a] = fmin(lo[a], xy[2 * i + a]), hi[a] = fmax(hi[a], xy[2 * i + a]);
  double w = fmax(hi[0] - lo[0], 1e-300), h = fmax(hi[1] - lo[1], 1e-300);
  b->cell = fmax(sqrt(w * h / (double)n) * 2.0, fmax(w, h) / 4096.0);
  b->x0 = lo[0], b->y0 = lo[1];
  b->nx = (long)(w / b->cell) + 1, b->ny = (long)(h / b->cell) + 1;
  size_t nc = (size_t)b->nx * (size_t)b->ny;
  b->start = tbld__calloc(nc + 1, sizeof(size_t));
  b->items = tbld__malloc(n + 1, sizeof(uint32_t));
  if (!b->start || !b->items) return TBLD_ENOMEM;
  for (int pass = 0; pass < 2; pass++) {
    for (size_t i = 0; i < n; i++) {
      size_t c = (size_t)((long)((xy[2 * i + 1] - b->y0) / b->cell) * b->nx + (long)((xy[2 * i] - b->x0) / b->cell));
      if (pass == 0) b->start[c + 1]++;
      else b->items[b->start[c]++] = (uint32_t)i;
    }
    if (pass == 0)
      for (size_t c = 0; c < nc; c++) b->start[c + 1] += b->start[c];
    else {
      memmove(b->start + 1, b->start, nc * sizeof(size_t));
      b->start[0] = 0;
    }
  }
  return TBLD_OK;
}

static void buckets_free(buckets *b) { free(b->start), free(b->items); }

/* The k nearest points in each quadrant around (x, y) within rmax: idx[q*k + i], d2 likewise, cnt[q]. */
typedef struct {
  uint32_t idx[4 * MAXK];
  double d2[4 * MAXK];
  int cnt[4];
} near_set;

static void quadrant_search(const buckets *b, double x, double y, int k, double rmax, near_set *s) {
  memset(s->cnt, 0, sizeof s->cnt);
  long ci = (long)floor((x - b->x0) / b->cell), cj = (long)floor((y - b->y0) / b->cell);
  long dx = ci < 0 ? -ci : ci >= b->nx ? ci - b->nx + 1 : 0, dy = cj < 0 ? -cj : cj >= b->ny ? cj - b->ny + 1 : 0;
  long r0 = dx > dy ? dx : dy, rlim = (long)(rmax / b->cell) + 2;
  for (long r = r0; r <= r0 + rlim; r++) {
    double reach = (double)(r - 1) * b->cell;
    if (reach > rmax) break;
    int done = r > r0;
    for (int q = 0; q < 4 && done; q++) done = s->cnt[q] == k && s->d2[q * k + k - 1] <= reach * reach;
    if (done) break;
    for (long j = cj - r; j <= cj + r; j++) {
      if (j < 0 || j >= b->ny) continue;
      long step = (r == 0 || j == cj - r || j == cj + r) ? 1 : 2 * r;
      for (long i = ci - r; i <= ci + r; i += step) {
        if (i < 0 || i >= b->nx) continue;
        size_t c = (size_t)(j * b->nx + i);
        for (size_t t = b->start[c]; t < b->start[c + 1]; t++) {
          uint32_t p = b->items[t];
          double ex = b->xy[2 * (size_t)p] - x, ey = b->xy[2 * (size_t)p + 1] - y, d2 = ex * ex + ey * ey;
          if (d2 > rmax * rmax) continue;
          int q = (ex >= 0 ? 0 : 1) + (ey >= 0 ? 0 : 2);
          uint32_t *qi = s->idx + q * k;
          double *qd = s->d2 + q * k;
          int n = s->cnt[q];
          if (n == k && d2 >= qd[k - 1]) continue;
          int at = n < k ? n : k - 1; /* insertion into the sorted list */
          while (at > 0 && qd[at - 1] > d2) {
            qd[at] = qd[at - 1], qi[at] = qi[at - 1];
            at--;
          }
          qd[at] = d2, qi[at] = p;
          if (n < k) s->cnt[q]++;
        }
      }
    }
  }
}

static double model_f(int model, double u, double expo) {
  switch (model) {
    case TBLD_VARIOGRAM_SPHERICAL: return u < 1 ? 1.5 * u - 0.5 * u * u * u : 1.0;
    case TBLD_VARIOGRAM_EXPONENTIAL: return 1.0 - exp(-3.0 * u);
    default: return pow(u, expo);
  }
}

double tbld__variogram(const tbld__variogram_model *v, double h) {
  return h <= 0 ? 0.0 : v->nugget + v->sill * model_f(v->model, h / v->range, v->exponent);
}

/* A small deterministic generator for the pair sample. */
static uint64_t lcg(uint64_t *s) {
  *s = *s * 6364136223846793005ull + 1442695040888963407ull;
  return *s >> 11;
}

#define NBINS 20

/* The empirical semivariogram of the points up to max_lag (a deterministic sample of pairs), and the model
 * of the three kinds that fits it best (weighted least squares over nugget, sill and range or exponent). */
static void variogram_fit(const buckets *B, double max_lag, tbld__variogram_model *out) {
  const buckets b = *B;
  const double *xy = b.xy, *z = b.z;
  size_t n = b.n;
  double sum[NBINS] = {0}, hs[NBINS] = {0}, cnt[NBINS] = {0};
  uint64_t seed = 12345;
  size_t samples = n < 1500 ? n : 1500;
  long reach = (long)(max_lag / b.cell) + 1;
  for (size_t s = 0; s < samples; s++) { /* all pairs of a random point within max_lag, every m-th */
    size_t i = n <= 1500 ? s : (size_t)(lcg(&seed) % n);
    double x = xy[2 * i], y = xy[2 * i + 1];
    long ci = (long)((x - b.x0) / b.cell), cj = (long)((y - b.y0) / b.cell);
    size_t total = 0;
    for (long j = cj - reach; j <= cj + reach; j++)
      for (long q = ci - reach; q <= ci + reach; q++)
        if (j >= 0 && j < b.ny && q >= 0 && q < b.nx) total += b.start[j * b.nx + q + 1] - b.start[j * b.nx + q];
    size_t m = total / 300 + 1, k = (size_t)(lcg(&seed) % m);
    for (long j = cj - reach; j <= cj + reach; j++)
      for (long q = ci - reach; q <= ci + reach; q++) {
        if (j < 0 || j >= b.ny || q < 0 || q >= b.nx) continue;
        size_t c = (size_t)(j * b.nx + q);
        for (size_t t = b.start[c]; t < b.start[c + 1]; t++, k++) {
          if (k % m) continue;
          uint32_t p = b.items[t];
          double h = hypot(xy[2 * (size_t)p] - x, xy[2 * (size_t)p + 1] - y);
          if (h <= 0 || h > max_lag) continue;
          int bin = (int)(h / max_lag * NBINS);
          if (bin >= NBINS) bin = NBINS - 1;
          double dz = z[p] - z[i];
          sum[bin] += 0.5 * dz * dz, hs[bin] += h, cnt[bin] += 1;
        }
      }
  }
  double g[NBINS], h[NBINS], w[NBINS];
  int nb = 0;
  for (int k = 0; k < NBINS; k++)
    if (cnt[k] > 0) g[nb] = sum[k] / cnt[k], h[nb] = hs[k] / cnt[k], w[nb] = cnt[k], nb++;
  tbld__variogram_model best = {TBLD_VARIOGRAM_POWER, 0.0, 1.0, max_lag, 1.0, INFINITY};
  double wsum = 0;
  for (int k = 0; k < nb; k++) wsum += w[k];
  for (int model = 0; model < 3 && nb >= 2; model++) {
    int ncand = model == TBLD_VARIOGRAM_POWER ? 18 : 30;
    for (int c = 0; c < ncand; c++) {
      double range = model == TBLD_VARIOGRAM_POWER ? max_lag : max_lag / 50.0 * pow(100.0, c / (double)(ncand - 1));
      double expo = model == TBLD_VARIOGRAM_POWER ? 0.2 + 0.1 * c : 1.0;
      double Sw = 0, Sf = 0, Sff = 0, Sg = 0, Sfg = 0;
      for (int k = 0; k < nb; k++) {
        double f = model_f(model, h[k] / range, expo);
        Sw += w[k], Sf += w[k] * f, Sff += w[k] * f * f, Sg += w[k] * g[k], Sfg += w[k] * f * g[k];
      }
      double det = Sw * Sff - Sf * Sf, c0 = 0, c1 = 0;
      if (det > 1e-300) c0 = (Sg * Sff - Sf * Sfg) / det, c1 = (Sw * Sfg - Sf * Sg) / det;
      if (!(det > 1e-300) || c0 < 0) c0 = 0, c1 = Sff > 0 ? Sfg / Sff : 0;
      if (c1 < 0) c1 = 0, c0 = Sg / Sw;
      double sse = 0;
      for (int k = 0; k < nb; k++) {
        double e = g[k] - c0 - c1 * model_f(model, h[k] / range, expo);
        sse += w[k] * e * e;
      }
      double rms = sqrt(sse / wsum);
      if (rms < best.fit_rms) best = (tbld__variogram_model){model, c0, c1, range, expo, rms};
    }
  }
  if (!(best.sill > 0)) best.sill = 1.0, best.fit_rms = NAN; /* no spread (or no pairs): any model will do */
  if (best.nugget < 1e-6 * best.sill) best.nugget = 1e-6 * best.sill; /* keeps the systems regular */
  *out = best;
}

/* Solves the (n+1) x (n+1) system in place (A row-major, b overwritten by x); 0 if it is singular. */
static int solve(double *A, double *b, int n) {
  for (int c = 0; c < n; c++) {
    int p = c;
    for (int r = c + 1; r < n; r++)
      if (fabs(A[r * n + c]) > fabs(A[p * n + c])) p = r;
    if (!(fabs(A[p * n + c]) > 1e-14)) return 0;
    if (p != c) {
      for (int k = 0; k < n; k++) {
        double t = A[c * n + k];
        A[c * n + k] = A[p * n + k], A[p * n + k] = t;
      }
      double t = b[c];
      b[c] = b[p], b[p] = t;
    }
    for (int r = c + 1; r < n; r++) {
      double f = A[r * n + c] / A[c * n + c];
      if (f == 0) continue;
      for (int k = c; k < n; k++) A[r * n + k] -= f * A[c * n + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = n - 1; c >= 0; c--) {
    double s = b[c];
    for (int k = c + 1; k < n; k++) s -= A[c * n + k] * b[k];
    b[c] = s / A[c * n + c];
  }
  return 1;
}

typedef struct {
  const buckets *b;
  const tbld__variogram_model *v;
  const tbld_grid_geometry *G;
  double *out;
  int k;
  double rmax, diag;
} krige_job;

#define ROWS_PER_JOB 8

static int krige_rows(tbld_context *wctx, size_t job, void *user) {
  (void)wctx;
  const krige_job *J = user;
  const buckets *b = J->b;
  double A[(4 * MAXK + 1) * (4 * MAXK + 1)], rhs[4 * MAXK + 1];
  near_set s;
  for (size_t j = job * ROWS_PER_JOB; j < (job + 1) * ROWS_PER_JOB && j < J->G->ny; j++)
    for (size_t i = 0; i < J->G->nx; i++) {
      double x = J->G->x0 + (double)i * J->G->dx, y = J->G->y0 + (double)j * J->G->dy;
      quadrant_search(b, x, y, J->k, J->rmax, &s);
      uint32_t idx[4 * MAXK];
      int n = 0;
      for (int q = 0; q < 4; q++)
        for (int t = 0; t < s.cnt[q]; t++) idx[n++] = s.idx[q * J->k + t];
      for (double r = J->rmax * 4; n < 3 && r < 4 * J->diag; r *= 4) { /* far from every point: look further */
        quadrant_search(b, x, y, J->k, r, &s);
        n = 0;
        for (int q = 0; q < 4; q++)
          for (int t = 0; t < s.cnt[q]; t++) idx[n++] = s.idx[q * J->k + t];
      }
      double *o = J->out + j * J->G->nx + i;
      if (!n) {
        *o = NAN;
        continue;
      }
      int exact = -1;
      for (int a = 0; a < n && exact < 0; a++)
        if (b->xy[2 * (size_t)idx[a]] == x && b->xy[2 * (size_t)idx[a] + 1] == y) exact = a;
      if (exact >= 0) {
        *o = b->z[idx[exact]];
        continue;
      }
      int m = n + 1;
      for (int a = 0; a < n; a++) {
        const double *pa = b->xy + 2 * (size_t)idx[a];
        for (int c = 0; c < n; c++) {
          const double *pc = b->xy + 2 * (size_t)idx[c];
          A[a * m + c] = a == c ? 0.0 : tbld__variogram(J->v, hypot(pa[0] - pc[0], pa[1] - pc[1]));
        }
        A[a * m + n] = 1.0, A[n * m + a] = 1.0;
        rhs[a] = tbld__variogram(J->v, hypot(pa[0] - x, pa[1] - y));
      }
      A[n * m + n] = 0.0, rhs[n] = 1.0;
      double zsum = 0;
      if (n >= 3 && solve(A, rhs, m)) {
        for (int a = 0; a < n; a++) zsum += rhs[a] * b->z[idx[a]];
      } else { /* inverse distance squared */
        double ws = 0;
        for (int a = 0; a < n; a++) {
          const double *pa = b->xy + 2 * (size_t)idx[a];
          double w = 1.0 / ((pa[0] - x) * (pa[0] - x) + (pa[1] - y) * (pa[1] - y));
          ws += w, zsum += w * b->z[idx[a]];
        }
        zsum /= ws;
      }
      *o = zsum;
    }
  return TBLD_OK;
}

int tbld__krige(tbld_context *ctx, const double *xy, const double *z, size_t n, const tbld_grid_geometry *G,
                size_t per_quadrant, double *out, tbld__variogram_model *model) {
  if (per_quadrant < 1 || per_quadrant > MAXK)
    return tbld__error(ctx, TBLD_EINVAL, "kriging: %zu neighbours per quadrant (1 to %d)", per_quadrant, MAXK);
  buckets b;
  if (buckets_build(&b, xy, z, n) != TBLD_OK) {
    buckets_free(&b);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory for kriging %zu points", n);
  }
  /* The neighbourhood scale: how far the nearest point is from the samples (95th percentile of 512). */
  double d[512];
  uint64_t seed = 99;
  near_set s;
  double diag = hypot(b.cell * (double)b.nx, b.cell * (double)b.ny);
  for (int t = 0; t < 512; t++) {
    double x = G->x0 + (double)(lcg(&seed) % G->nx) * G->dx, y = G->y0 + (double)(lcg(&seed) % G->ny) * G->dy;
    quadrant_search(&b, x, y, 1, diag, &s);
    d[t] = INFINITY;
    for (int q = 0; q < 4; q++)
      if (s.cnt[q]) d[t] = fmin(d[t], sqrt(s.d2[q]));
  }
  for (int a = 1; a < 512; a++) /* insertion sort: small */
    for (int c = a; c > 0 && d[c - 1] > d[c]; c--) {
      double t = d[c];
      d[c] = d[c - 1], d[c - 1] = t;
    }
  double near95 = isfinite(d[486]) ? d[486] : diag;
  double rmax = 4.0 * near95 + 2.0 * b.cell;
  variogram_fit(&b, rmax, model);
  krige_job J = {&b, model, G, out, (int)per_quadrant, rmax, diag};
  int rc = tbld__parallel(ctx, (G->ny + ROWS_PER_JOB - 1) / ROWS_PER_JOB, krige_rows, &J);
  buckets_free(&b);
  return rc;
}
