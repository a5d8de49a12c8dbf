/* Clustering: region growing of near-coplanar faces (same label and object) into flat polygons with holes. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "pca.h"
#include "polyset.h"
#include "../core/versioned.h"

typedef struct {
  const tbld_mesh *m;
  const double *fn;  /* unit face normals */
  const int64_t *adj;
  int32_t *owner;    /* cluster of each face, -1 none yet */
  uint32_t *queue;   /* the cluster's faces in the order they joined */
  double cos_tol, dist_tol[TBLD_LABEL_SLOTS + 1]; /* per label (the last: any other label), already halved */
  int by_object;
} grower;

static double tol_of(const grower *g, uint8_t label) {
  return g->dist_tol[label < TBLD_LABEL_SLOTS ? label : TBLD_LABEL_SLOTS];
}

static int fits(const grower *g, size_t f, size_t seed, const tbld_plane *p) {
  const tbld_mesh *m = g->m;
  double tol = tol_of(g, m->label[seed]);
  if (m->label[f] != m->label[seed] || m->material[f] != m->material[seed] ||
      (g->by_object && m->object[f] != m->object[seed]))
    return 0;
  if (tbld__dot(g->fn + 3 * f, p->normal) < g->cos_tol) return 0;
  for (int k = 0; k < 3; k++) {
    double r[3];
    tbld__sub(tbld__vtx(m, f, k), p->point, r);
    if (fabs(tbld__dot(r, p->normal)) > tol) return 0;
  }
  return 1;
}

/* Grows cluster c from seed: with refit, the plane follows the faces (refitted each time the cluster has
 * grown by a quarter); without, against the plane p given. Returns the faces taken (queue[0..n)). */
static size_t grow(grower *g, size_t seed, int32_t c, int refit, tbld_plane *p) {
  const tbld_mesh *m = g->m;
  tbld__moments s;
  tbld__moments_init(&s, tbld__vtx(m, seed, 0));
  size_t n = 0, head = 0, next_fit = 4;
  g->owner[seed] = c, g->queue[n++] = (uint32_t)seed;
  tbld__moments_add(&s, tbld__vtx(m, seed, 0), tbld__vtx(m, seed, 1), tbld__vtx(m, seed, 2));
  while (head < n) {
    size_t f = g->queue[head++];
    for (int k = 0; k < 3; k++) {
      int64_t h = g->adj[3 * f + k];
      if (h < 0 || g->owner[h] != -1 || !fits(g, (size_t)h, seed, p)) continue;
      g->owner[h] = c, g->queue[n++] = (uint32_t)h;
      if (!refit) continue;
      tbld__moments_add(&s, tbld__vtx(m, h, 0), tbld__vtx(m, h, 1), tbld__vtx(m, h, 2));
      if (n >= next_fit) {
        tbld_plane q;
        if (tbld__moments_plane(&s, &q) == TBLD_OK) *p = q;
        next_fit = n + n / 4 + 1;
      }
    }
  }
  if (refit) {
    tbld_plane q;
    if (n > 1 && tbld__moments_plane(&s, &q) == TBLD_OK) *p = q;
  }
  return n;
}

/* The seed face's own plane. */
static void face_plane(const grower *g, size_t f, tbld_plane *p) {
  memset(p, 0, sizeof *p);
  for (int k = 0; k < 3; k++) {
    p->normal[k] = g->fn[3 * f + k];
    p->point[k] = (tbld__vtx(g->m, f, 0)[k] + tbld__vtx(g->m, f, 1)[k] + tbld__vtx(g->m, f, 2)[k]) / 3.0;
  }
}

/* A terrain face facing up (the height field's faces). */
static int up(const grower *g, size_t f, size_t seed) {
  const tbld_mesh *m = g->m;
  return m->label[f] == TBLD_LABEL_TERRAIN && g->fn[3 * f + 2] > 0.01 && m->label[seed] == TBLD_LABEL_TERRAIN &&
         m->material[f] == m->material[seed] && (!g->by_object || m->object[f] == m->object[seed]);
}

/* The connected region of terrain faces facing up around seed (queue[0..n)), as cluster c. */
static size_t grow_heightfield(grower *g, size_t seed, int32_t c) {
  size_t n = 0, head = 0;
  g->owner[seed] = c, g->queue[n++] = (uint32_t)seed;
  while (head < n) {
    size_t f = g->queue[head++];
    for (int k = 0; k < 3; k++) {
      int64_t h = g->adj[3 * f + k];
      if (h >= 0 && g->owner[h] == -1 && up(g, (size_t)h, seed)) g->owner[h] = c, g->queue[n++] = (uint32_t)h;
    }
  }
  return n;
}

/* The face adjacency (adj, 3 nt entries), refusing a non-manifold edge, naming it. */
static int manifold_adjacency(tbld_context *ctx, const tbld_mesh *m, int64_t *adj) {
  tbld__edges e;
  if (tbld__edges_build(m, &e) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "clustering: out of memory");
  int rc = TBLD_OK;
  for (size_t i = 0; i < e.nedges && rc == TBLD_OK; i++)
    if (e.start[i + 1] - e.start[i] > 2)
      rc = tbld__error(ctx, TBLD_ENONMANIFOLD, "clustering: edge (%u, %u) has %zu faces: the mesh is not a 2-manifold",
                       (unsigned)(e.he[e.start[i]].key >> 32), (unsigned)(uint32_t)e.he[e.start[i]].key,
                       e.start[i + 1] - e.start[i]);
  if (rc == TBLD_OK) tbld__edges_adjacency(&e, m->nt, adj);
  tbld__edges_free(&e);
  return rc;
}

static int cluster_body(tbld_context *ctx, const tbld_mesh *mesh, const tbld_cluster_options *opts, tbld_polyset **out) {
  tbld_cluster_options o;
  if (tbld__take_cluster_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  int bad_label = 0;
  for (int l = 0; l < TBLD_LABEL_SLOTS; l++) bad_label |= !(o.label_tol[l] >= 0) || !isfinite(o.label_tol[l]);
  if (!(o.angle_tol >= 0 && o.angle_tol < 90) || !(o.dist_tol >= 0) || !isfinite(o.dist_tol) || bad_label)
    return tbld__error(ctx, TBLD_EINVAL, "cluster options: angle_tol %g (want 0 to 90 degrees), dist_tol %g and "
                       "label_tol (want >= 0)", o.angle_tol, o.dist_tol);
  int rc = TBLD_OK;
  size_t nt = mesh->nt;
  double *fn = tbld__malloc(3 * nt + 1, sizeof(double));
  int64_t *adj = tbld__malloc(3 * nt + 1, sizeof(int64_t));
  int32_t *owner = tbld__malloc(nt + 1, sizeof(int32_t));
  uint32_t *queue = tbld__malloc(nt + 1, sizeof(uint32_t));
  tbld__polyset_builder b;
  tbld__polyset_builder_init(&b, mesh);
  if (!fn || !adj || !owner || !queue) rc = tbld__error(ctx, TBLD_ENOMEM, "clustering: out of memory");
  if (rc == TBLD_OK) rc = manifold_adjacency(ctx, mesh, adj);
  if (rc == TBLD_OK) rc = tbld__progress(ctx, 0.2); /* the height fields and planes grown: the rest */
  if (rc == TBLD_OK) {
    for (size_t f = 0; f < nt; f++) tbld__tri_normal(mesh, f, fn + 3 * f), owner[f] = -1;
    /* half the tolerance for the planes, half for the chains: the old and the new surface then both lie within
     * half of it of each plane */
    grower g = {mesh, fn, adj, owner, queue, cos(o.angle_tol * 3.14159265358979323846 / 180.0), {0}, o.by_object};
    for (int l = 0; l <= TBLD_LABEL_SLOTS; l++)
      g.dist_tol[l] = 0.5 * (l < TBLD_LABEL_SLOTS && o.label_tol[l] > 0 ? o.label_tol[l] : o.dist_tol);
    int32_t nc = 0;
    /* terrain height fields first: one polygon per region of 8 faces or more (smaller ones go to the planes) */
    for (size_t seed = 0; seed < nt && rc == TBLD_OK && o.terrain_tin; seed++) {
      if (owner[seed] != -1 || !up(&g, seed, seed)) continue;
      size_t n = grow_heightfield(&g, seed, nc);
      if (n < 8) {
        for (size_t i = 0; i < n; i++) owner[queue[i]] = -2; /* not a seed again; released below */
        continue;
      }
      tbld_plane p;
      memset(&p, 0, sizeof p);
      p.normal[2] = 1;
      for (size_t i = 0; i < n; i++) /* the mean corner, a point to project about */
        for (int k = 0; k < 3; k++)
          for (int d = 0; d < 3; d++) p.point[d] += tbld__vtx(mesh, queue[i], k)[d] / (3.0 * (double)n);
      rc = tbld__polyset_builder_add(&b, &p, queue, n, tol_of(&g, TBLD_LABEL_TERRAIN), 1);
      nc++;
    }
    for (size_t f = 0; f < nt; f++)
      if (owner[f] == -2) owner[f] = -1;
    for (size_t seed = 0; seed < nt && rc == TBLD_OK; seed++) {
      if (tbld__progress_items(ctx, 0.2, 1, seed, nt) != TBLD_OK) {
        rc = TBLD_ECANCELED;
        break;
      }
      if (owner[seed] != -1) continue;
      tbld_plane p;
      face_plane(&g, seed, &p);
      size_t n = grow(&g, seed, nc, 1, &p);
      int strays = 0; /* faces the final plane no longer holds: grow again against it, fixed */
      for (size_t i = 0; i < n && !strays; i++) strays = !fits(&g, queue[i], seed, &p) && queue[i] != seed;
      if (strays || (n > 0 && !fits(&g, seed, seed, &p))) {
        for (size_t i = 0; i < n; i++) owner[queue[i]] = -1;
        if (!fits(&g, seed, seed, &p)) face_plane(&g, seed, &p);
        n = grow(&g, seed, nc, 0, &p);
      }
      rc = tbld__polyset_builder_add(&b, &p, queue, n, tol_of(&g, mesh->label[seed]), 0);
      nc++;
    }
    if (rc != TBLD_OK && rc != TBLD_ECANCELED) rc = tbld__error(ctx, rc, "clustering: out of memory");
  }
  if (rc == TBLD_OK) rc = tbld__polyset_builder_finish(ctx, &b, out);
  tbld__polyset_builder_free(&b);
  free(fn), free(adj), free(owner), free(queue);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_mesh_cluster(tbld_context *ctx, const tbld_mesh *mesh, const tbld_cluster_options *opts, tbld_polyset **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  return TBLD__STAGE(ctx, "clustering", cluster_body(ctx, mesh, opts, out));
}
