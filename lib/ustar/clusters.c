/* U*'s corefinement by clusters: faces of A and B linked by meeting boxes, each cluster corefined apart
 * from the others on the worker threads and merged back; faces far from the other shell never reach CGAL. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../shim/shim.h"
#include "ustar_internal.h"

typedef struct {
  const tbld_mesh *m[2];    /* A, B */
  size_t nbatch;
  size_t *off[2], *faces[2]; /* batch k's faces of A (B): faces[s][off[s][k] .. off[s][k + 1]) */
  tbld_shim_corefined (*out)[2];
  uint32_t **vmap[2];       /* batch k: its input vertices in A's (B's) numbering */
  size_t *nvin[2];
} plan;

static int corefine_batch(tbld_context *ctx, size_t k, void *user) {
  plan *p = user;
  tbld_mesh *sub[2] = {NULL, NULL};
  int rc = TBLD_OK;
  for (int s = 0; s < 2 && rc == TBLD_OK; s++) {
    sub[s] = tbld__mesh_subset(p->m[s], p->faces[s] + p->off[s][k], p->off[s][k + 1] - p->off[s][k], &p->vmap[s][k]);
    if (!sub[s]) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
    else p->nvin[s][k] = sub[s]->nv;
  }
  if (rc == TBLD_OK) rc = tbld_shim_corefine(ctx, sub[0], sub[1], p->out[k]);
  /* corefinement only adds vertices: the first ones are the input's, in its order (compared by value: CGAL
   * may turn -0 into 0) */
  for (int s = 0; s < 2 && rc == TBLD_OK; s++) {
    int same = p->out[k][s].nv >= sub[s]->nv;
    for (size_t i = 0; same && i < 3 * sub[s]->nv; i++) same = p->out[k][s].xyz[i] == sub[s]->xyz[i];
    if (!same) rc = tbld__error(ctx, TBLD_EINTERNAL, "U*: the corefinement renumbered the input vertices of cluster %zu", k);
  }
  tbld_mesh_free(sub[0]), tbld_mesh_free(sub[1]);
  return rc;
}

/* Cells of a g x g grid over box all (xy) that the box b covers. */
static void cell_range(const double *all, size_t g, const double *b, size_t r[4]) {
  for (int k = 0; k < 2; k++) {
    double w = (all[3 + k] - all[k]) / (double)g, lo = floor((b[k] - all[k]) / w), hi = floor((b[3 + k] - all[k]) / w);
    r[2 * k] = lo < 0 ? 0 : lo >= (double)g ? g : (size_t)lo;
    r[2 * k + 1] = hi < 0 ? 0 : hi >= (double)g ? g - 1 : (size_t)hi; /* empty when r[2k] > r[2k+1] */
    if (hi < 0) r[2 * k] = 1, r[2 * k + 1] = 0;
  }
}

static int boxes_meet(const double *p, const double *q) {
  for (int k = 0; k < 3; k++)
    if (p[k] > q[3 + k] || q[k] > p[3 + k]) return 0;
  return 1;
}

static void face_box(const tbld_mesh *m, size_t f, double *bx) {
  for (int k = 0; k < 3; k++) bx[k] = INFINITY, bx[3 + k] = -INFINITY;
  for (int j = 0; j < 3; j++)
    for (int k = 0; k < 3; k++) {
      double x = m->xyz[3 * (size_t)m->tri[3 * f + j] + k];
      if (x < bx[k]) bx[k] = x;
      if (x > bx[3 + k]) bx[3 + k] = x;
    }
}

/* The grid side for n boxes over all: about one cell per box, coarser while the boxes would fill more
 * than 16 cells each on average (few boxes as large as the whole). */
static size_t grid_side(const double *all, const double *box, size_t n) {
  size_t g = (size_t)ceil(sqrt((double)n)), r[4];
  if (g > 2048) g = 2048;
  for (; g > 1; g /= 2) {
    size_t entries = 0;
    for (size_t c = 0; c < n; c++) {
      cell_range(all, g, box + 6 * c, r);
      if (r[0] <= r[1] && r[2] <= r[3]) entries += (r[1] - r[0] + 1) * (r[3] - r[2] + 1);
    }
    if (entries <= 16 * n + g * g) break;
  }
  return g;
}

/* Pairs each face of A with the faces of B whose box meets its own (B's grown a little, so rounding never
 * lets a cut reach a face left out); the faces linked through such pairs form a cluster. sel[f] for face
 * f of A, sel[a->nt + f] for face f of B: its cluster (a node number), SIZE_MAX when it meets no box. */
static int clusters(const tbld_mesh *a, const tbld_mesh *b, size_t *sel) {
  size_t na = a->nt, nb = b->nt;
  size_t *up = tbld__malloc(na + nb + 1, sizeof(size_t)), *cell_off = NULL, *cell = NULL, *cur = NULL;
  double *box = tbld__malloc(6 * nb + 1, sizeof(double));
  uint8_t *met = tbld__calloc(na + nb + 1, 1);
  int rc = TBLD_ENOMEM;
  if (!up || !box || !met) goto done;
  for (size_t i = 0; i < na + nb; i++) up[i] = i;
  double all[6];
  tbld__bbox(b->xyz, b->nv, all);
  double grow = 1e-7 * (fmax(fmax(all[3] - all[0], all[4] - all[1]), all[5] - all[2]) + 1.0);
  for (size_t f = 0; f < nb; f++) {
    face_box(b, f, box + 6 * f);
    for (int k = 0; k < 3; k++) box[6 * f + k] -= grow, box[6 * f + 3 + k] += grow;
  }
  for (int k = 0; k < 3; k++) all[k] -= 2 * grow, all[3 + k] += 2 * grow;
  size_t g = grid_side(all, box, nb), r[4];
  if (!(cell_off = tbld__calloc(g * g + 1, sizeof(size_t))) || !(cur = tbld__malloc(g * g + 1, sizeof(size_t))))
    goto done;
  for (size_t f = 0; f < nb; f++) {
    cell_range(all, g, box + 6 * f, r);
    for (size_t j = r[2]; j <= r[3]; j++)
      for (size_t i = r[0]; i <= r[1]; i++) cell_off[j * g + i + 1]++;
  }
  for (size_t i = 0; i < g * g; i++) cell_off[i + 1] += cell_off[i];
  if (!(cell = tbld__malloc(cell_off[g * g] + 1, sizeof(size_t)))) goto done;
  memcpy(cur, cell_off, g * g * sizeof(size_t));
  for (size_t f = 0; f < nb; f++) {
    cell_range(all, g, box + 6 * f, r);
    for (size_t j = r[2]; j <= r[3]; j++)
      for (size_t i = r[0]; i <= r[1]; i++) cell[cur[j * g + i]++] = f;
  }
  for (size_t f = 0; f < na; f++) {
    double fb[6];
    face_box(a, f, fb);
    cell_range(all, g, fb, r);
    for (size_t j = r[2]; j <= r[3]; j++)
      for (size_t i = r[0]; i <= r[1]; i++)
        for (size_t q = cell_off[j * g + i]; q < cell_off[j * g + i + 1]; q++) {
          size_t h = cell[q];
          if (!boxes_meet(fb, box + 6 * h)) continue;
          met[f] = met[na + h] = 1;
          size_t x = tbld__uf_find(up, f), y = tbld__uf_find(up, na + h);
          if (x != y) up[x] = y;
        }
  }
  for (size_t i = 0; i < na + nb; i++) sel[i] = met[i] ? tbld__uf_find(up, i) : SIZE_MAX;
  rc = TBLD_OK;
done:
  free(up), free(box), free(met), free(cell_off), free(cell), free(cur);
  return rc;
}

/* Appends the corefined pieces s (0: A, 1: B) of every batch to the faces of m no batch took. */
static int merge(const plan *p, int s, const size_t *sel, tbld_shim_corefined *c) {
  const tbld_mesh *m = p->m[s];
  size_t nv = m->nv, nt = 0, ncut = 0;
  for (size_t f = 0; f < m->nt; f++) nt += sel[f] == SIZE_MAX;
  for (size_t k = 0; k < p->nbatch; k++) {
    const tbld_shim_corefined *o = &p->out[k][s];
    nv += o->nv - p->nvin[s][k], nt += o->nt, ncut += o->ncut;
  }
  memset(c, 0, sizeof *c);
  c->nv = nv, c->nt = nt, c->ncut = ncut;
  c->xyz = tbld__malloc(3 * nv + 1, sizeof(double));
  c->tri = tbld__malloc(3 * nt + 1, sizeof(uint32_t));
  c->origin = tbld__malloc(nt + 1, sizeof(uint32_t));
  c->cut = tbld__malloc(2 * ncut + 1, sizeof(uint32_t));
  if (!c->xyz || !c->tri || !c->origin || !c->cut) return TBLD_ENOMEM;
  memcpy(c->xyz, m->xyz, 3 * m->nv * sizeof(double));
  size_t t = 0, e = 0, v = m->nv;
  for (size_t f = 0; f < m->nt; f++)
    if (sel[f] == SIZE_MAX) memcpy(c->tri + 3 * t, m->tri + 3 * f, 3 * sizeof(uint32_t)), c->origin[t++] = (uint32_t)f;
  for (size_t k = 0; k < p->nbatch; k++) {
    const tbld_shim_corefined *o = &p->out[k][s];
    size_t nin = p->nvin[s][k], base = v;
    const uint32_t *vm = p->vmap[s][k];
    const size_t *faces = p->faces[s] + p->off[s][k];
    memcpy(c->xyz + 3 * v, o->xyz + 3 * nin, 3 * (o->nv - nin) * sizeof(double));
    v += o->nv - nin;
#define MAPV(x) ((x) < nin ? vm[x] : (uint32_t)(base + (x) - nin))
    for (size_t f = 0; f < o->nt; f++, t++) {
      for (int j = 0; j < 3; j++) c->tri[3 * t + j] = MAPV(o->tri[3 * f + j]);
      c->origin[t] = (uint32_t)faces[o->origin[f]];
    }
    for (size_t i = 0; i < 2 * o->ncut; i++) c->cut[e++] = MAPV(o->cut[i]);
#undef MAPV
  }
  return TBLD_OK;
}

int tbld__ustar_corefine(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, tbld_shim_corefined c[2]) {
  memset(c, 0, 2 * sizeof *c);
  plan p;
  memset(&p, 0, sizeof p);
  p.m[0] = a, p.m[1] = b;
  size_t n = a->nt + b->nt, *sel = tbld__malloc(n + 1, sizeof(size_t));
  size_t *weight = tbld__calloc(n + 1, sizeof(size_t)), *batch_of = tbld__malloc(n + 1, sizeof(size_t));
  double t0 = tbld__now();
  int rc = sel && weight && batch_of ? clusters(a, b, sel) : TBLD_ENOMEM;
  double t1 = tbld__now();
  if (rc != TBLD_OK) goto done;
  /* clusters into batches of about equal size, a few per thread, each cluster whole */
  size_t total = 0, ncl = 0;
  for (size_t i = 0; i < n; i++)
    if (sel[i] != SIZE_MAX) weight[sel[i]]++, total++;
  int threads = tbld_context_threads(ctx);
  size_t target = total / (size_t)(8 * (threads > 0 ? threads : 2)) + 1;
  if (target < 20000) target = 20000;
  if (ctx->test.batch_faces > 0) target = (size_t)ctx->test.batch_faces; /* smaller batches, for the tests */
  size_t acc = 0;
  for (size_t q = 0; q < n; q++) {
    batch_of[q] = SIZE_MAX;
    if (!weight[q]) continue;
    ncl++;
    if (acc == 0) p.nbatch++;
    batch_of[q] = p.nbatch - 1;
    acc += weight[q];
    if (acc >= target) acc = 0;
  }
  for (int s = 0; s < 2 && rc == TBLD_OK; s++) {
    size_t nf = p.m[s]->nt;
    const size_t *ss = sel + (s ? a->nt : 0);
    p.off[s] = tbld__calloc(p.nbatch + 2, sizeof(size_t));
    p.faces[s] = tbld__malloc(total + 1, sizeof(size_t));
    p.vmap[s] = tbld__calloc(p.nbatch + 1, sizeof(uint32_t *));
    p.nvin[s] = tbld__calloc(p.nbatch + 1, sizeof(size_t));
    if (!p.off[s] || !p.faces[s] || !p.vmap[s] || !p.nvin[s]) {
      rc = TBLD_ENOMEM;
      break;
    }
    for (size_t f = 0; f < nf; f++)
      if (ss[f] != SIZE_MAX) p.off[s][batch_of[ss[f]] + 2]++;
    for (size_t k = 0; k < p.nbatch; k++) p.off[s][k + 2] += p.off[s][k + 1];
    for (size_t f = 0; f < nf; f++)
      if (ss[f] != SIZE_MAX) p.faces[s][p.off[s][batch_of[ss[f]] + 1]++] = f;
  }
  if (rc == TBLD_OK && !(p.out = tbld__calloc(p.nbatch + 1, sizeof *p.out))) rc = TBLD_ENOMEM;
  if (rc != TBLD_OK) goto done;
  rc = tbld__parallel(ctx, p.nbatch, corefine_batch, &p);
  double t2 = tbld__now();
  for (int s = 0; s < 2 && rc == TBLD_OK; s++) rc = merge(&p, s, sel + (s ? a->nt : 0), &c[s]);
  tbld__log(ctx, TBLD_LOG_DEBUG, "U*: %zu cluster(s) of faces whose boxes meet (%.2f s): %zu of A's %zu faces, %zu "
            "of B's %zu, corefined in %zu batch(es) (%.2f s), merged (%.2f s)", ncl, t1 - t0, p.off[0][p.nbatch],
            a->nt, p.off[1][p.nbatch], b->nt, p.nbatch, t2 - t1, tbld__now() - t2);
done:
  if (rc == TBLD_ENOMEM) tbld__error(ctx, rc, "out of memory corefining %zu and %zu faces", a->nt, b->nt);
  for (size_t k = 0; p.out && k < p.nbatch; k++) tbld_shim_corefined_free(&p.out[k][0]), tbld_shim_corefined_free(&p.out[k][1]);
  for (int s = 0; s < 2; s++) {
    for (size_t k = 0; p.vmap[s] && k < p.nbatch; k++) free(p.vmap[s][k]);
    free(p.vmap[s]), free(p.off[s]), free(p.faces[s]), free(p.nvin[s]);
  }
  free(sel), free(p.out), free(weight), free(batch_of);
  return rc;
}
