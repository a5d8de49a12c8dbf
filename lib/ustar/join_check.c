/* The check of one join of the union of solids near its cut: the full topology, the self-intersection test
 * only where the join made new points. */
#include <stdlib.h>
#include <string.h>

#include "../core/selfint.h"
#include "ustar_internal.h"

/* An open-addressing set of points (exact coordinates), for "does x or y have this point". */
typedef struct {
  const double **slot; /* each a point's 3 coordinates, NULL when empty */
  size_t mask;
} point_set;

static size_t hash_point(const double *p) {
  uint64_t h = 1469598103934665603u, w[3];
  memcpy(w, p, sizeof w);
  for (int k = 0; k < 3; k++) h = (h ^ w[k]) * 1099511628211u, h ^= h >> 29;
  return (size_t)h;
}

static void set_add(point_set *s, const double *p) {
  size_t i = hash_point(p) & s->mask;
  while (s->slot[i] && memcmp(s->slot[i], p, 3 * sizeof *p)) i = (i + 1) & s->mask;
  s->slot[i] = p;
}

static int set_has(const point_set *s, const double *p) {
  for (size_t i = hash_point(p) & s->mask; s->slot[i]; i = (i + 1) & s->mask)
    if (!memcmp(s->slot[i], p, 3 * sizeof *p)) return 1;
  return 0;
}

/* The faces of j with a point that neither x nor y has, and the faces sharing a vertex with those (calloc'd,
 * NULL on OOM). */
static uint8_t *near_new_points(const tbld_mesh *x, const tbld_mesh *y, const tbld_mesh *j) {
  size_t n = x->nv + y->nv, cap = 16;
  while (cap < 2 * n) cap *= 2;
  point_set s = {tbld__calloc(cap, sizeof(double *)), cap - 1};
  uint8_t *fresh = tbld__calloc(j->nv + 1, 1), *near = tbld__calloc(j->nv + 1, 1), *focus = tbld__calloc(j->nt + 1, 1);
  if (!s.slot || !fresh || !near || !focus) {
    free(s.slot), free(fresh), free(near), free(focus);
    return NULL;
  }
  for (size_t v = 0; v < x->nv; v++) set_add(&s, x->xyz + 3 * v);
  for (size_t v = 0; v < y->nv; v++) set_add(&s, y->xyz + 3 * v);
  for (size_t v = 0; v < j->nv; v++) fresh[v] = !set_has(&s, j->xyz + 3 * v);
  for (size_t f = 0; f < j->nt; f++) {
    const uint32_t *t = j->tri + 3 * f;
    if (fresh[t[0]] || fresh[t[1]] || fresh[t[2]]) near[t[0]] = near[t[1]] = near[t[2]] = 1;
  }
  for (size_t f = 0; f < j->nt; f++) {
    const uint32_t *t = j->tri + 3 * f;
    focus[f] = near[t[0]] || near[t[1]] || near[t[2]];
  }
  free(s.slot), free(fresh), free(near);
  return focus;
}

int tbld__join_fit(tbld_context *ctx, const tbld_mesh *x, const tbld_mesh *y, const tbld_mesh *j, int *fit) {
  *fit = 0;
  tbld_check_options co = TBLD_CHECK_OPTIONS_INIT;
  co.self_intersections = 0;
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  int rc = tbld_mesh_check(ctx, j, &co, &r);
  if (rc != TBLD_OK || !r.closed) return rc;
  if (ctx->test.union_trust_joins > 0) return *fit = 1, TBLD_OK; /* tests: what the group's full check must catch */
  uint8_t *focus = near_new_points(x, y, j), *hit = tbld__calloc(j->nt + 1, 1);
  if (!focus || !hit) rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory checking a join");
  if (rc == TBLD_OK) rc = tbld__intersecting_faces(ctx, j->xyz, j->nv, j->tri, j->nt, NULL, focus, hit);
  size_t f = 0;
  while (rc == TBLD_OK && f < j->nt && !hit[f]) f++;
  *fit = rc == TBLD_OK && f == j->nt;
  free(focus), free(hit);
  return rc;
}
