/* U*: corefine two shells, classify the patches between intersection curves by side, keep and stitch. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../shim/shim.h"
#include "ustar_internal.h"
#include "../core/versioned.h"

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return x < y ? -1 : x > y;
}

static uint64_t ekey(uint32_t a, uint32_t b) { return a < b ? ((uint64_t)a << 32) | b : ((uint64_t)b << 32) | a; }

/* Marks in keep[] the faces of the corefined piece c to keep: patches between cut edges, each judged by
 * the centroid of its largest face against the other shell. A patch lying on the other shell is kept when
 * its normal agrees with the other's (same) or not (opposite) as on_same / on_opp say. Faces cut from input
 * faces >= nreal (the skirt) are never kept and form patches of their own. */
static int select_faces(tbld_context *ctx, const tbld_shim_corefined *c, size_t nreal, const tbld__sider *other, int keep,
                        int on_same, int on_opp, uint8_t *keepf, size_t *npatch, size_t *nkept) {
  *npatch = *nkept = 0;
  tbld_mesh view = {c->nv, c->nt, c->xyz, c->tri, NULL, NULL, NULL, NULL};
  int64_t *adj = tbld__malloc(3 * c->nt + 1, sizeof(int64_t));
  uint64_t *cut = tbld__malloc(c->ncut + 1, sizeof(uint64_t));
  size_t *up = tbld__malloc(c->nt + 1, sizeof(size_t)), *best = tbld__malloc(c->nt + 1, sizeof(size_t));
  double *area = tbld__malloc(c->nt + 1, sizeof(double));
  int rc = TBLD_ENOMEM;
  if (!adj || !cut || !up || !best || !area) goto done;
  for (size_t i = 0; i < c->ncut; i++) cut[i] = ekey(c->cut[2 * i], c->cut[2 * i + 1]);
  qsort(cut, c->ncut, sizeof *cut, cmp_u64);
  uint8_t *lab = tbld__calloc(c->nt + 1, 1);
  int32_t *obj = tbld__calloc(c->nt + 1, sizeof(int32_t));
  view.label = lab, view.object = obj;
  rc = lab && obj ? tbld_mesh_face_adjacency(ctx, &view, adj, 3 * c->nt) : TBLD_ENOMEM;
  if (rc == TBLD_OK) rc = tbld_mesh_face_areas(ctx, &view, area, c->nt);
  free(lab), free(obj);
  if (rc != TBLD_OK) goto done;
  for (size_t f = 0; f < c->nt; f++) up[f] = f;
  for (size_t f = 0; f < c->nt; f++)
    for (int k = 0; k < 3; k++) {
      int64_t g = adj[3 * f + k];
      if (g < 0) continue;
      uint64_t key = ekey(c->tri[3 * f + k], c->tri[3 * f + (k + 1) % 3]);
      if (bsearch(&key, cut, c->ncut, sizeof *cut, cmp_u64)) continue; /* an intersection curve */
      if ((c->origin[f] >= nreal) != (c->origin[g] >= nreal)) continue; /* where the skirt meets A */
      size_t a = tbld__uf_find(up, f), b = tbld__uf_find(up, (size_t)g);
      if (a != b) up[a] = b;
    }
  for (size_t f = 0; f < c->nt; f++) best[f] = SIZE_MAX;
  for (size_t f = 0; f < c->nt; f++) {
    size_t r = tbld__uf_find(up, f);
    if (c->origin[f] < nreal && (best[r] == SIZE_MAX || area[f] > area[best[r]])) best[r] = f;
  }
  for (size_t r = 0; r < c->nt; r++) { /* the side of each patch, kept in keepf[root] meanwhile */
    if (best[r] == SIZE_MAX) continue;
    (*npatch)++;
    const uint32_t *t = c->tri + 3 * best[r];
    double p[3];
    for (int k = 0; k < 3; k++)
      p[k] = (c->xyz[3 * (size_t)t[0] + k] + c->xyz[3 * (size_t)t[1] + k] + c->xyz[3 * (size_t)t[2] + k]) / 3.0;
    int side;
    double n[3];
    if ((rc = tbld__side_of(ctx, other, p, &side, n)) != TBLD_OK) goto done;
    if (side) keepf[r] = side == keep;
    else { /* on the other shell: the normals decide */
      const double *x = c->xyz + 3 * (size_t)t[0], *y = c->xyz + 3 * (size_t)t[1], *z = c->xyz + 3 * (size_t)t[2];
      double u[3], v[3], w[3];
      tbld__sub(y, x, u), tbld__sub(z, x, v), tbld__cross(u, v, w);
      keepf[r] = (uint8_t)(tbld__dot(w, n) > 0 ? on_same : on_opp);
    }
    *nkept += keepf[r];
  }
  for (size_t f = 0; f < c->nt; f++) keepf[f] = keepf[tbld__uf_find(up, f)];
  rc = TBLD_OK;
done:
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "out of memory classifying %zu faces", c->nt);
  free(adj), free(cut), free(up), free(best), free(area);
  return rc;
}

/* Refuses an input that is not an oriented 2-manifold without self-intersections, naming the faces. */
static int check_input(tbld_context *ctx, const tbld_mesh *m, const char *name) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  int rc = tbld_mesh_check(ctx, m, NULL, &r);
  if (rc != TBLD_OK) return rc;
  if (r.self_intersections)
    return tbld__error(ctx, TBLD_ESELFINTERSECT, "U*: shell %s intersects itself: faces %u and %u (objects %d, %d)", name,
                       r.ex_intersection[0], r.ex_intersection[1], m->object[r.ex_intersection[0]],
                       m->object[r.ex_intersection[1]]);
  if (r.nonmanifold_edges || r.nonmanifold_vertices || r.inconsistent_edges || r.degenerate_faces || r.duplicate_faces)
    return tbld__error(ctx, TBLD_ENONMANIFOLD, "U*: shell %s is not an oriented 2-manifold (%llu non-manifold edges, "
                       "%llu non-manifold vertices, %llu inconsistent edges, %llu degenerate, %llu duplicate faces; "
                       "run tbld-check)", name, (unsigned long long)r.nonmanifold_edges,
                       (unsigned long long)r.nonmanifold_vertices, (unsigned long long)r.inconsistent_edges,
                       (unsigned long long)r.degenerate_faces, (unsigned long long)r.duplicate_faces);
  return TBLD_OK;
}

typedef struct {
  const tbld_mesh *m[2];
} inputs;

static int check_job(tbld_context *ctx, size_t i, void *user) {
  const inputs *in = user;
  return check_input(ctx, in->m[i], i ? "B" : "A");
}

/* Classifying one shell's corefined faces against the other shell: job 0 for A, 1 for B, on two threads. */
typedef struct {
  const tbld_shim_corefined *c;
  size_t nreal;
  const tbld_mesh *other;
  int keep, on_same, on_opp;
  tbld__sider s; /* of the other shell */
  uint8_t *keepf;
  size_t npatch, nkept;
} classify;

static int classify_job(tbld_context *ctx, size_t i, void *user) {
  classify *k = (classify *)user + i;
  int rc = tbld__sider_init(ctx, &k->s, k->other);
  return rc == TBLD_OK ? select_faces(ctx, k->c, k->nreal, &k->s, k->keep, k->on_same, k->on_opp, k->keepf, &k->npatch,
                                      &k->nkept)
                       : rc;
}

/* Pieces of B the cut never reached (no vertex on an intersection curve): kept whole (floating above the
 * terrain, say) or dropped whole (buried). Counted per connected piece and logged. */
static int untouched(tbld_context *ctx, const tbld_shim_corefined *c, const uint8_t *keep, tbld_ustar_report *rep) {
  uint8_t *oncut = tbld__calloc(c->nv + 1, 1);
  size_t *up = tbld__malloc(c->nv + 1, sizeof(size_t));
  if (!oncut || !up) {
    free(oncut), free(up);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  for (size_t i = 0; i < 2 * c->ncut; i++) oncut[c->cut[i]] = 1;
  for (size_t v = 0; v < c->nv; v++) up[v] = v;
  for (size_t f = 0; f < c->nt; f++)
    for (int k = 1; k < 3; k++) {
      size_t a = tbld__uf_find(up, c->tri[3 * f]), b = tbld__uf_find(up, c->tri[3 * f + k]);
      if (a != b) up[a] = b;
    }
  for (size_t v = 0; v < c->nv; v++)
    if (oncut[v]) oncut[tbld__uf_find(up, v)] = 1;
  uint8_t *seen = tbld__calloc(c->nv + 1, 1);
  if (!seen) {
    free(oncut), free(up);
    return tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  for (size_t f = 0; f < c->nt; f++) {
    size_t r = tbld__uf_find(up, c->tri[3 * f]);
    if (oncut[r] || seen[r]) continue;
    seen[r] = 1;
    if (keep[f]) rep->b_untouched_kept++;
    else rep->b_untouched_dropped++;
  }
  if (rep->b_untouched_kept || rep->b_untouched_dropped)
    tbld__log(ctx, TBLD_LOG_WARNING, "U*: %zu piece(s) of B meet A nowhere and were kept whole (floating), %zu were "
              "dropped whole (buried, or beyond A's border)", rep->b_untouched_kept, rep->b_untouched_dropped);
  free(oncut), free(up), free(seen);
  return TBLD_OK;
}

int tbld_ustar(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int keep_a, int keep_b, tbld_mesh **out,
               tbld_ustar_report *report) {
  return tbld__ustar_run(ctx, a, b, keep_a, keep_b, 0, out, report);
}

static int ustar_body(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int keep_a, int keep_b, int checked,
                      tbld_mesh **out, tbld_ustar_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, a && b, "a or b is NULL");
  TBLD_CHECK_ARG(ctx, (keep_a == TBLD_SIDE_POS || keep_a == TBLD_SIDE_NEG) && (keep_b == TBLD_SIDE_POS || keep_b == TBLD_SIDE_NEG),
                 "keep_a and keep_b must be TBLD_SIDE_POS or TBLD_SIDE_NEG");
  if (tbld__check_ustar_report(ctx, report) != TBLD_OK) return TBLD_EINVAL;
  TBLD_CHECK_ARG(ctx, a->nt && b->nt, "a or b has no face");
  tbld_ustar_report rep = TBLD_USTAR_REPORT_INIT;
  tbld_shim_corefined c[2];
  tbld_mesh *skirted = NULL; /* A with its skirt, when B reaches A's border */
  uint8_t *ka = NULL, *kb = NULL;
  memset(c, 0, sizeof c);
  double t0 = tbld__now(), tc, tk, ts;
  inputs in = {{a, b}}; /* both at once, on two threads (one alone when the other is known valid) */
  tbld__progress_jobs(ctx, 0, 0.25);
  int skirt = !(checked & TBLD__NO_SKIRT);
  checked &= TBLD__CHECKED_A | TBLD__CHECKED_B;
  int rc = checked == (TBLD__CHECKED_A | TBLD__CHECKED_B) ? TBLD_OK
           : checked == TBLD__CHECKED_A                   ? check_input(ctx, b, "B")
           : checked == TBLD__CHECKED_B                   ? check_input(ctx, a, "A")
                                                          : tbld__parallel(ctx, 2, check_job, &in);
  tc = tbld__now();
  tbld__progress_jobs(ctx, 0.25, 0.85);
  /* B beyond an open A's border: a skirt up (down) from the border cuts it off on the side B is kept on */
  if (rc == TBLD_OK && skirt) rc = tbld__ustar_skirt(ctx, a, b, keep_b, &skirted);
  const tbld_mesh *aa = skirted ? skirted : a;
  if (rc == TBLD_OK) rc = tbld__ustar_corefine(ctx, aa, b, c);
  tk = tbld__now();
  if (rc == TBLD_OK) {
    ka = tbld__calloc(c[0].nt + 1, 1), kb = tbld__calloc(c[1].nt + 1, 1);
    if (!ka || !kb) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  }
  /* On the other shell, one copy at most, A's: kept where the two agree (same orientation) for a union or
   * an intersection (keep_a == keep_b), where they are opposite for a difference; B's never. */
  int same = keep_a == keep_b;
  classify cl[2] = {{&c[0], a->nt, b, keep_a, same, !same, {0}, ka, 0, 0}, {&c[1], b->nt, aa, keep_b, 0, 0, {0}, kb, 0, 0}};
  if (rc == TBLD_OK) rc = tbld__progress(ctx, 0.85);
  tbld__progress_jobs(ctx, 0.85, 0.95);
  if (rc == TBLD_OK) rc = tbld__parallel(ctx, 2, classify_job, cl);
  rep.patches_a = cl[0].npatch, rep.kept_a = cl[0].nkept, rep.patches_b = cl[1].npatch, rep.kept_b = cl[1].nkept;
  if (rc == TBLD_OK) rc = untouched(ctx, &c[1], kb, &rep);
  ts = tbld__now();
  tbld_mesh *joined = NULL;
  uint32_t *vmap[2] = {NULL, NULL};
  size_t nused = 0;
  if (rc == TBLD_OK) { /* only the vertices of kept faces */
    for (int k = 0; k < 2 && rc == TBLD_OK; k++) {
      const uint8_t *keep = k ? kb : ka;
      vmap[k] = tbld__malloc(c[k].nv + 1, sizeof(uint32_t));
      if (!vmap[k]) {
        rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
        break;
      }
      memset(vmap[k], 0xff, (c[k].nv + 1) * sizeof(uint32_t));
      for (size_t f = 0; f < c[k].nt; f++) {
        if (!keep[f]) continue;
        *(k ? &rep.faces_b : &rep.faces_a) += 1;
        for (int j = 0; j < 3; j++) {
          uint32_t v = c[k].tri[3 * f + j];
          if (vmap[k][v] == UINT32_MAX) vmap[k][v] = (uint32_t)nused++;
        }
      }
    }
  }
  if (rc == TBLD_OK && !(joined = tbld__mesh_alloc(nused, rep.faces_a + rep.faces_b)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory for the joined shell");
  if (rc == TBLD_OK) {
    size_t t = 0;
    for (int k = 0; k < 2; k++) {
      const tbld_shim_corefined *p = c + k;
      const tbld_mesh *src = k ? b : a;
      const uint8_t *keep = k ? kb : ka;
      for (size_t v = 0; v < p->nv; v++)
        if (vmap[k][v] != UINT32_MAX) memcpy(joined->xyz + 3 * (size_t)vmap[k][v], p->xyz + 3 * v, 3 * sizeof(double));
      /* With opposite sides the piece kept on its negative side turns over, so the shell is consistent:
       * the pit in terrain outside a solid faces the air, a solid above the terrain faces outward. */
      int flip = k ? keep_b == TBLD_SIDE_NEG && keep_a == TBLD_SIDE_POS : keep_a == TBLD_SIDE_NEG && keep_b == TBLD_SIDE_POS;
      for (size_t f = 0; f < p->nt; f++) {
        if (!keep[f]) continue;
        for (int j = 0; j < 3; j++) joined->tri[3 * t + (flip && j ? 3 - j : j)] = vmap[k][p->tri[3 * f + j]];
        tbld__face_copy(joined, t++, src, p->origin[f]);
      }
    }
    /* Stitch: the intersection vertices of both pieces are the very same points. */
    tbld_mesh *w = NULL, *clean = NULL;
    size_t collapsed = 0;
    if (tbld__mesh_weld(joined, &w) != TBLD_OK || tbld__ustar_clean(w, &clean, &collapsed) != TBLD_OK)
      rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory stitching");
    tbld_mesh_free(joined);
    joined = clean ? clean : w;
    if (clean) tbld_mesh_free(w);
    if (collapsed)
      tbld__log(ctx, TBLD_LOG_DEBUG, "U*: %zu edge(s) a few ulps long (rounding slivers of the cut) collapsed", collapsed);
    size_t flipped = 0;
    if (rc == TBLD_OK && joined && tbld__ustar_flip_caps(joined, &flipped) != TBLD_OK)
      rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory stitching");
    if (flipped) tbld__log(ctx, TBLD_LOG_DEBUG, "U*: %zu rounding cap(s) along the cut flipped away", flipped);
  }
  if (rc == TBLD_OK) {
    *out = joined;
    joined = NULL;
    tbld__give_ustar_report(report, &rep);
    tbld__log(ctx, TBLD_LOG_INFO, "U*: kept %zu of %zu patches of A (%zu faces), %zu of %zu of B (%zu faces)",
              rep.kept_a, rep.patches_a, rep.faces_a, rep.kept_b, rep.patches_b, rep.faces_b);
    tbld__log(ctx, TBLD_LOG_DEBUG, "U*: %.2f s checking the inputs, %.2f s skirt and corefinement, %.2f s "
              "classifying, %.2f s stitching", tc - t0, tk - tc, ts - tk, tbld__now() - ts);
  }
  tbld_mesh_free(joined);
  free(vmap[0]), free(vmap[1]);
  free(ka), free(kb);
  tbld__sider_free(&cl[0].s), tbld__sider_free(&cl[1].s);
  tbld_mesh_free(skirted);
  tbld_shim_corefined_free(&c[0]), tbld_shim_corefined_free(&c[1]);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld__ustar_run(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, int keep_a, int keep_b, int checked,
                    tbld_mesh **out, tbld_ustar_report *report) {
  return TBLD__STAGE(ctx, "U*", ustar_body(ctx, a, b, keep_a, keep_b, checked, out, report));
}
