/* The shell of one tile: U* of its terrain and its cut solids, the points made on its sides set to their exact
 * values, and the walls on its sides taken away, so that its border there is what the neighbour's is. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../ustar/ustar_internal.h"

typedef struct {
  double along, z;
} spt;

static int cmp_spt(const void *a, const void *b) {
  const spt *p = a, *q = b;
  return p->along < q->along ? -1 : p->along > q->along ? 1 : p->z < q->z ? -1 : p->z > q->z;
}

/* The vertices of m on side (a = c), sorted by their place along it. */
static spt *side_points(const tbld_mesh *m, int a, double c, size_t *n) {
  spt *s = tbld__malloc(m->nv + 1, sizeof *s);
  *n = 0;
  for (size_t v = 0; s && v < m->nv; v++)
    if (m->xyz[3 * v + a] == c) s[(*n)++] = (spt){m->xyz[3 * v + 1 - a], m->xyz[3 * v + 2]};
  if (s) qsort(s, *n, sizeof *s, cmp_spt);
  return s;
}

/* Index of the point of s[0..n) nearest along u (n > 0). */
static size_t nearest(const spt *s, size_t n, double u) {
  size_t lo = 0, hi = n;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (s[mid].along < u) lo = mid + 1;
    else hi = mid;
  }
  if (lo == n) return n - 1;
  return lo > 0 && u - s[lo - 1].along < s[lo].along - u ? lo - 1 : lo;
}

/* The terrain's height at u on the side: along the edge between its two border points around u. */
static double terrain_at(const spt *t, size_t n, double u, int *ok) {
  size_t k = nearest(t, n, u);
  if (t[k].along == u) return *ok = 1, t[k].z;
  size_t i = t[k].along < u ? k : k - 1;
  if ((t[k].along < u && k + 1 >= n) || (t[k].along > u && k == 0)) return *ok = 0, 0;
  *ok = 1;
  return t[i].z + (t[i + 1].z - t[i].z) * ((u - t[i].along) / (t[i + 1].along - t[i].along));
}

/* The points U* made on side (a = c) set to where they belong: on the side, at the place of the cut solid's
 * point there, at the terrain's height between its border points (a wall's foot). */
static int settle_side(tbld_mesh *j, const tbld_mesh *terrain, const tbld_mesh *solids, int a, double c) {
  size_t nt, ns;
  spt *t = side_points(terrain, a, c, &nt), *s = side_points(solids, a, c, &ns);
  if (!t || !s) {
    free(t), free(s);
    return TBLD_ENOMEM;
  }
  double eps = 1e-6 + 1e-12 * fabs(c);
  for (size_t v = 0; v < j->nv; v++) {
    double *p = j->xyz + 3 * v;
    if (!(fabs(p[a] - c) <= eps)) continue;
    p[a] = c;
    double u = p[1 - a], epsu = 1e-6 + 1e-12 * fabs(u), epsz = 1e-6 + 1e-12 * fabs(p[2]);
    size_t k;
    if (ns && fabs(s[k = nearest(s, ns, u)].along - u) <= epsu) { /* on a cut solid's vertical edge */
      p[1 - a] = s[k].along;
      int exact = 0;
      for (size_t q = k; q < ns && s[q].along == s[k].along && !exact; q++) exact = s[q].z == p[2];
      for (size_t q = k; q-- > 0 && s[q].along == s[k].along && !exact;) exact = s[q].z == p[2];
      int ok = 0;
      double zt = nt ? terrain_at(t, nt, s[k].along, &ok) : 0;
      if (!exact && ok && fabs(zt - p[2]) <= epsz) p[2] = zt;
    } else if (nt && fabs(t[k = nearest(t, nt, u)].along - u) <= epsu && fabs(t[k].z - p[2]) <= epsz) {
      p[1 - a] = t[k].along, p[2] = t[k].z;
    }
  }
  free(t), free(s);
  return TBLD_OK;
}

/* j without the building faces lying on a side of rect and without the vertices no face uses. */
static tbld_mesh *drop_side_walls(const tbld_mesh *j, const double rect[4]) {
  uint8_t *keep = tbld__malloc(j->nt + 1, 1);
  uint32_t *map = tbld__malloc(j->nv + 1, sizeof(uint32_t));
  tbld_mesh *m = NULL;
  if (!keep || !map) goto out;
  size_t nk = 0, nv = 0;
  static const int axis[4] = {0, 1, 0, 1};
  for (size_t f = 0; f < j->nt; f++) {
    keep[f] = 1;
    for (int s = 0; s < 4 && keep[f] && j->label[f] != TBLD_LABEL_TERRAIN; s++) {
      int on = 1;
      for (int k = 0; k < 3; k++) on &= j->xyz[3 * (size_t)j->tri[3 * f + k] + axis[s]] == rect[s];
      if (on) keep[f] = 0;
    }
    nk += keep[f];
  }
  memset(map, 0xff, (j->nv + 1) * sizeof(uint32_t));
  for (size_t f = 0; f < j->nt; f++)
    for (int k = 0; keep[f] && k < 3; k++)
      if (map[j->tri[3 * f + k]] == UINT32_MAX) map[j->tri[3 * f + k]] = (uint32_t)nv++;
  if (!(m = tbld__mesh_alloc(nv, nk))) goto out;
  for (size_t v = 0; v < j->nv; v++)
    if (map[v] != UINT32_MAX) memcpy(m->xyz + 3 * (size_t)map[v], j->xyz + 3 * v, 3 * sizeof(double));
  for (size_t f = 0, t = 0; f < j->nt; f++) {
    if (!keep[f]) continue;
    for (int k = 0; k < 3; k++) m->tri[3 * t + k] = map[j->tri[3 * f + k]];
    tbld__face_copy(m, t++, j, f);
  }
out:
  free(keep), free(map);
  return m;
}

static int join_body(tbld_context *ctx, const tbld_mesh *terrain, const tbld_mesh *solids, const double rect[4],
                     tbld_mesh **out, tbld_ustar_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, terrain && solids && rect, "terrain, solids or rect is NULL");
  TBLD_CHECK_ARG(ctx, rect[0] < rect[2] && rect[1] < rect[3], "the tile's rectangle is empty");
  if (!solids->nt) return tbld_mesh_append(ctx, terrain, NULL, 0, out);
  tbld_mesh *j = NULL;
  int rc = tbld__ustar_run(ctx, terrain, solids, TBLD_SIDE_POS, TBLD_SIDE_POS, TBLD__NO_SKIRT, &j, report);
  if (rc != TBLD_OK) return rc;
  tbld__mesh_changed(j);
  static const int axis[4] = {0, 1, 0, 1};
  for (int s = 0; s < 4 && rc == TBLD_OK; s++) rc = settle_side(j, terrain, solids, axis[s], rect[s]);
  if (rc == TBLD_OK && !(*out = drop_side_walls(j, rect))) rc = TBLD_ENOMEM;
  tbld_mesh_free(j);
  if (rc == TBLD_ENOMEM) return tbld__error(ctx, rc, "out of memory for the tile's shell");
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_tile_join(tbld_context *ctx, const tbld_mesh *terrain, const tbld_mesh *solids, const double rect[4],
                   tbld_mesh **out, tbld_ustar_report *report) {
  return TBLD__STAGE(ctx, "tile", join_body(ctx, terrain, solids, rect, out, report));
}
