/* The self-intersection tests: the box tree's pairs in parts (a fixed count, so the figures do not depend on the
 * threads), each part's pairs tested in batches by the shim; counts and the smallest pair, or the pairs found. */
#include <stdlib.h>
#include <string.h>

#include "boxtree.h"
#include "selfint.h"

enum { PARTS = 16, BATCH = 8192 };

typedef struct {
  const tbld__boxtree *tree;
  const double *xyz;
  const uint32_t *tri;
  const uint8_t *focus;
  uint8_t *sfocus; /* focus by sorted place in the tree (NULL without a focus) */
  uint64_t max;
  int collect; /* keep the meeting pairs (to mark faces), not only count them */
  struct part {
    uint64_t pairs;
    uint32_t first[2];
    uint32_t *met; /* collect: the pairs that meet, two faces each */
    size_t nmet, cap;
    uint32_t buf[2 * BATCH];
    uint8_t meet[BATCH];
    size_t nbuf;
    tbld_context *ctx;
    int rc;
  } *part;
} si_run;

/* The buffered pairs tested; 1 to stop (the limit reached, or an error in part->rc). */
static int flush(si_run *r, struct part *p) {
  size_t n = p->nbuf;
  p->nbuf = 0;
  if (!n) return 0;
  if ((p->rc = tbld_shim_faces_meet(p->ctx, r->xyz, r->tri, p->buf, n, p->meet)) != TBLD_OK) return 1;
  for (size_t k = 0; k < n; k++) {
    if (!p->meet[k]) continue;
    uint32_t a = p->buf[2 * k], b = p->buf[2 * k + 1];
    if (a > b) a = b, b = p->buf[2 * k];
    if (p->pairs == 0 || a < p->first[0] || (a == p->first[0] && b < p->first[1])) p->first[0] = a, p->first[1] = b;
    if (r->collect) {
      if (!tbld__grow((void **)&p->met, &p->cap, 2 * (p->nmet + 1), sizeof *p->met)) {
        p->rc = TBLD_ENOMEM;
        return 1;
      }
      p->met[2 * p->nmet] = a, p->met[2 * p->nmet + 1] = b, p->nmet++;
    }
    if (++p->pairs == r->max && r->max) return 1;
  }
  return 0;
}

typedef struct {
  si_run *r;
  struct part *p;
} pair_ctx;

static int on_pair(void *user, size_t a, size_t b) {
  pair_ctx *c = user;
  uint32_t fa = c->r->tree->id[a], fb = c->r->tree->id[b];
  if (c->r->focus && !c->r->focus[fa] && !c->r->focus[fb]) return 0;
  c->p->buf[2 * c->p->nbuf] = fa, c->p->buf[2 * c->p->nbuf + 1] = fb;
  return ++c->p->nbuf == BATCH ? flush(c->r, c->p) : 0;
}

static int part_job(tbld_context *wctx, size_t i, void *user) {
  si_run *r = user;
  struct part *p = &r->part[i];
  p->ctx = wctx, p->first[0] = p->first[1] = UINT32_MAX;
  size_t n = r->tree->n, from = n * i / PARTS, to = n * (i + 1) / PARTS;
  pair_ctx c = {r, p};
  int stopped = r->sfocus ? tbld__boxtree_pairs_kept(r->tree, from, to, r->sfocus, on_pair, &c)
                          : tbld__boxtree_pairs(r->tree, from, to, on_pair, &c);
  if (!stopped) flush(r, p);
  return p->rc;
}

/* Builds the tree and runs the parts; r->part then holds their results (free with run_free). */
static int run(tbld_context *ctx, si_run *r, const double *xyz, size_t nv, const uint32_t *tri, size_t nt,
               const uint8_t *deg, tbld__boxtree *tree) {
  r->xyz = xyz, r->tri = tri, r->tree = tree;
  if (tbld__boxtree_faces(xyz, nv, tri, nt, deg, tree) != TBLD_OK || !(r->part = tbld__calloc(PARTS, sizeof *r->part)) ||
      (r->focus && !(r->sfocus = tbld__malloc(tree->n + 1, 1)))) {
    tbld__boxtree_free(tree);
    return tbld__error(ctx, TBLD_ENOMEM, "self-intersection test: out of memory");
  }
  for (size_t k = 0; r->sfocus && k < tree->n; k++) r->sfocus[k] = r->focus[tree->id[k]];
  int rc = tbld__parallel(ctx, PARTS, part_job, r);
  tbld__boxtree_free(tree);
  return rc;
}

static void run_free(si_run *r) {
  for (size_t i = 0; r->part && i < PARTS; i++) free(r->part[i].met);
  free(r->part), free(r->sfocus);
}

int tbld__self_intersections(tbld_context *ctx, const double *xyz, size_t nv, const uint32_t *tri, size_t nt,
                             const uint8_t *deg, uint64_t max, tbld_shim_si *out) {
  si_run r;
  tbld__boxtree tree;
  memset(&r, 0, sizeof r);
  r.max = max;
  memset(out, 0, sizeof *out);
  out->first[0] = out->first[1] = UINT32_MAX;
  int rc = run(ctx, &r, xyz, nv, tri, nt, deg, &tree);
  for (size_t i = 0; rc == TBLD_OK && i < PARTS; i++) {
    const struct part *p = &r.part[i];
    out->pairs += p->pairs;
    if (p->pairs && (p->first[0] < out->first[0] || (p->first[0] == out->first[0] && p->first[1] < out->first[1])))
      out->first[0] = p->first[0], out->first[1] = p->first[1];
  }
  if (max && out->pairs >= max) out->pairs = max, out->stopped = 1;
  run_free(&r);
  return rc;
}

int tbld__intersecting_faces(tbld_context *ctx, const double *xyz, size_t nv, const uint32_t *tri, size_t nt,
                             const uint8_t *deg, const uint8_t *focus, uint8_t *hit) {
  si_run r;
  tbld__boxtree tree;
  memset(&r, 0, sizeof r);
  r.focus = focus, r.collect = 1;
  int rc = run(ctx, &r, xyz, nv, tri, nt, deg, &tree);
  for (size_t i = 0; rc == TBLD_OK && i < PARTS; i++)
    for (size_t k = 0; k < 2 * r.part[i].nmet; k++) hit[r.part[i].met[k]] = 1;
  run_free(&r);
  return rc;
}
