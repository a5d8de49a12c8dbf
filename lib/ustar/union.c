/* Union of closed solids (building meshes that overlap or share walls): groups of overlapping boxes, each
 * group joined pairwise by U* with both outsides kept, the groups on the worker threads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "../core/topo.h"
#include "ustar_internal.h"
#include "../core/versioned.h"

typedef struct {
  tbld_mesh **solid;    /* per solid, in group order (kept to the end: a failed join of halves retries them) */
  size_t *goff, *gsol;  /* group g: solids gsol[goff[g] .. goff[g + 1]) */
  tbld_mesh **result;   /* per group */
  size_t *moved;        /* per group: vertex copies made where solids touch along an edge or at a corner */
  uint8_t *fate;        /* per solid, in group order: 1 joined once grown by gap, 2 left out (its join was not valid) */
  double gap;
  const tbld_union_options *o; /* for the names of the objects */
  size_t big;           /* a group of this many solids or more is made as a tree on the worker threads */
  /* group g's unions of ranges of solids made so far, by node of its tree of halves (root 0, children 2k + 1
   * and 2k + 2), from memo[4 (goff[g] + g)]: a failed join of a range then adds its halves without making
   * them again */
  tbld_mesh **memo;
  size_t *memo_moved;
  /* per group: 1 when each join is checked in full (its union checked near the cuts failed the full check) */
  uint8_t *strict;
} groups;

/* Who solid s of object obj is, for a message: "building 'NAME' (solid 3)" when the options name the
 * object, else "solid 3 (object 7)". */
static const char *who(const tbld_union_options *o, size_t s, int32_t obj, char *buf, size_t n) {
  if (o->object_names && obj >= 0 && (size_t)obj < o->num_object_names && o->object_names[obj])
    snprintf(buf, n, "building '%s' (solid %zu)", o->object_names[obj], s);
  else
    snprintf(buf, n, "solid %zu (object %d)", s, (int)obj);
  return buf;
}

/* The node of range [lo, hi) in the tree of halves of a group of n solids. */
static size_t node_of(size_t n, size_t lo, size_t hi) {
  size_t k = 0, a = 0, b = n;
  while (a != lo || b != hi) {
    size_t mid = a + (b - a) / 2;
    if (hi <= mid) k = 2 * k + 1, b = mid;
    else k = 2 * k + 2, a = mid;
  }
  return k;
}

/* Group g's memo slot of range [lo, hi). */
static size_t memo_at(const groups *G, size_t g, size_t lo, size_t hi) {
  return 4 * (G->goff[g] + g) + node_of(G->goff[g + 1] - G->goff[g], lo, hi);
}

/* A copy of mesh m into *out (NULL: NULL), with its check verdict. */
static int copy_checked(tbld_context *ctx, const tbld_mesh *m, tbld_mesh **out) {
  *out = NULL;
  if (!m) return TBLD_OK;
  int rc = tbld_mesh_append(ctx, m, NULL, 0, out);
  if (rc == TBLD_OK) tbld__mesh_keep_verdict(m, *out);
  return rc;
}

/* Keeps a copy of m (with moved vertex copies), the union of group g's range [lo, hi), for a failed join
 * above it; not for the whole group, which no join asks for again. */
static int memo_keep(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, const tbld_mesh *m, size_t moved) {
  if (lo == 0 && hi == G->goff[g + 1] - G->goff[g]) return TBLD_OK;
  size_t at = memo_at(G, g, lo, hi);
  int rc = copy_checked(ctx, m, &G->memo[at]);
  if (rc == TBLD_OK) G->memo_moved[at] = moved;
  return rc;
}

/* Solid i of group g is left out: the unions made of ranges with it are dropped (made again, they pass it over). */
static void memo_forget(groups *G, size_t g, size_t i) {
  size_t k = 0, a = 0, b = G->goff[g + 1] - G->goff[g], base = 4 * (G->goff[g] + g);
  while (b - a > 1) {
    if (G->memo_moved[base + k] != SIZE_MAX) tbld_mesh_free(G->memo[base + k]), G->memo[base + k] = NULL, G->memo_moved[base + k] = SIZE_MAX;
    size_t mid = a + (b - a) / 2;
    if (i < mid) k = 2 * k + 1, b = mid;
    else k = 2 * k + 2, a = mid;
  }
}

/* Group g's memo freed (its union is made). */
static void memo_free(groups *G, size_t g) {
  for (size_t k = 4 * (G->goff[g] + g); k < 4 * (G->goff[g + 1] + g + 1); k++)
    tbld_mesh_free(G->memo[k]), G->memo[k] = NULL, G->memo_moved[k] = SIZE_MAX;
}

/* The object id most faces of m carry (-1 if none): names a solid in messages. */
static int32_t object_of(const tbld_mesh *m) {
  for (size_t f = 0; f < m->nt; f++)
    if (m->object[f] >= 0) return m->object[f];
  return -1;
}

/* Why a solid is unfit for the union (NULL: fit, closed, an oriented 2-manifold, no self-intersection). */
static const char *unfit(const tbld_check_report *r) {
  if (r->self_intersections) return "self-intersecting";
  if (!r->closed) return "not closed";
  if (r->nonmanifold_edges || r->nonmanifold_vertices || r->inconsistent_edges || r->degenerate_faces || r->duplicate_faces)
    return "not an oriented 2-manifold";
  return NULL;
}

/* One solid is fit for the union; *why (may be NULL) says why not. */
static int solid_ok(tbld_context *ctx, const tbld_mesh *m, int *ok, const char **why) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  int rc = tbld_mesh_check(ctx, m, NULL, &r);
  if (rc != TBLD_OK) return rc;
  const char *w = unfit(&r);
  *ok = !w;
  if (why) *why = w;
  if (w && !why)
    tbld__log(ctx, TBLD_LOG_DEBUG, "solid union: a join has %llu self-intersecting pairs, %llu boundary, %llu "
              "non-manifold edges, %llu non-manifold vertices, %llu degenerate faces", (unsigned long long)r.self_intersections,
              (unsigned long long)r.boundary_edges, (unsigned long long)r.nonmanifold_edges,
              (unsigned long long)r.nonmanifold_vertices, (unsigned long long)r.degenerate_faces);
  return TBLD_OK;
}

/* The solids unfit for the union, mended on the worker threads. */
typedef struct {
  const tbld_union_options *o;
  tbld_mesh **piece;
  size_t *unfit;      /* their indices */
  const char **why;   /* per unfit solid */
  uint8_t *fate;      /* per unfit solid: 1 repaired, 2 left out */
} mending;

/* Unfit solid i: replaced by its alpha wrap when that is fit, else left out with a warning (skip_invalid) or
 * refused. */
static int mend_unfit(tbld_context *ctx, size_t i, void *user) {
  mending *M = user;
  const tbld_union_options *o = M->o;
  size_t s = M->unfit[i];
  tbld_mesh **piece = M->piece + s;
  int32_t obj = object_of(*piece);
  size_t nt = (*piece)->nt;
  char name[320];
  if (o->repair_alpha > 0) {
    tbld_mesh *w = NULL;
    int ok = 0, rc = tbld__solid_wrap(ctx, *piece, o->repair_alpha, o->repair_offset, obj, &w);
    if (rc == TBLD_ENOMEM) return rc;
    if (rc == TBLD_OK) rc = solid_ok(ctx, w, &ok, NULL);
    else tbld__ok(ctx);
    if (rc == TBLD_OK && ok) {
      tbld__log(ctx, TBLD_LOG_WARNING, "solid union: %s, %zu faces, %s: replaced by its alpha wrap (%zu faces, %g m "
                "outside)", who(o, s, obj, name, sizeof name), nt, M->why[i], w->nt, o->repair_offset);
      tbld_mesh_free(*piece), *piece = w;
      M->fate[i] = 1;
      return TBLD_OK;
    }
    tbld_mesh_free(w);
    if (rc != TBLD_OK) return rc;
  }
  const char *also = o->repair_alpha > 0 ? ", and its alpha wrap is not valid" : "";
  if (!o->skip_invalid)
    return tbld__error(ctx, TBLD_ENONMANIFOLD, "solid union: %s is %s%s: not a closed oriented 2-manifold without "
                       "self-intersections (run tbld-check on it, or skip such solids)", who(o, s, obj, name, sizeof name),
                       M->why[i], also);
  tbld__log(ctx, TBLD_LOG_WARNING, "solid union: %s, %zu faces, left out: %s%s", who(o, s, obj, name, sizeof name), nt,
            M->why[i], also);
  tbld_mesh_free(*piece), *piece = NULL;
  M->fate[i] = 2;
  return TBLD_OK;
}

/* Every solid checked; the unfit ones mended (repaired, left out or refused). */
static int mend_all(tbld_context *ctx, const tbld_union_options *o, tbld_mesh **piece, size_t ns, tbld_union_report *rep) {
  mending M = {o, piece, tbld__malloc(ns + 1, sizeof(size_t)), tbld__malloc(ns + 1, sizeof(char *)),
               tbld__calloc(ns + 1, 1)};
  int rc = M.unfit && M.why && M.fate ? TBLD_OK : tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
  size_t n = 0;
  for (size_t s = 0; s < ns && rc == TBLD_OK; s++) {
    int ok = 0;
    if (s % 64 == 0 && (rc = tbld__progress(ctx, 0.1 * (double)s / (double)ns)) != TBLD_OK) break;
    rc = solid_ok(ctx, piece[s], &ok, &M.why[n]);
    if (rc == TBLD_OK && !ok) M.unfit[n++] = s;
  }
  double t0 = tbld__now();
  tbld__progress_jobs(ctx, 0.1, 0.4);
  if (rc == TBLD_OK) rc = tbld__parallel(ctx, n, mend_unfit, &M);
  if (rc == TBLD_OK && n) tbld__log(ctx, TBLD_LOG_INFO, "solid union: %zu unfit solids mended in %.2f s", n, tbld__now() - t0);
  for (size_t i = 0; rc == TBLD_OK && i < n; i++) rep->repaired += M.fate[i] == 1, rep->left_out += M.fate[i] == 2;
  free(M.unfit), free((void *)M.why), free(M.fate);
  return rc;
}

/* A join's U* failed on a union checked near its cuts: the group is made again with every join checked in full. */
enum { UNSURE = -1000 };

/* X ∪ Y of group g into *out, set apart where they only touch, checked (in full when the group is strict, else
 * near the cut, both inputs taken as valid): *out NULL when the join is not a valid solid. */
static int join(tbld_context *ctx, const groups *G, size_t g, const tbld_mesh *x, const tbld_mesh *y, tbld_mesh **out,
                size_t *moved) {
  tbld_mesh *next = NULL, *sep = NULL;
  int ok = 0, strict = G->strict[g];
  *out = NULL;
  if (ctx->test.union_join_faces > 0 && y->nt > (size_t)ctx->test.union_join_faces) return TBLD_OK; /* tests */
  tbld_log_fn log = ctx->log_fn; /* U*'s own lines (floating pieces, patches kept) say nothing here */
  ctx->log_fn = NULL;
  int checked = strict ? TBLD__CHECKED_A : TBLD__CHECKED_A | TBLD__CHECKED_B;
  int rc = tbld__ustar_run(ctx, x, y, TBLD_SIDE_POS, TBLD_SIDE_POS, checked, &next, NULL);
  ctx->log_fn = log;
  if (!strict && rc != TBLD_OK && rc != TBLD_ENOMEM && rc != TBLD_ECANCELED) /* an input taken as valid was not */
    return tbld__error(ctx, UNSURE, "solid union: a join checked near its cut failed: %s", tbld_context_errmsg(ctx));
  if (rc == TBLD_OK && tbld__unpinch(next, G->gap, &sep, moved) != TBLD_OK) rc = tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  tbld_mesh_free(next);
  if (rc == TBLD_OK && strict) rc = solid_ok(ctx, sep, &ok, NULL);
  else if (rc == TBLD_OK) rc = tbld__join_fit(ctx, x, y, sep, &ok);
  if (rc == TBLD_OK && ok) *out = sep, sep = NULL;
  tbld_mesh_free(sep);
  return rc;
}

/* A copy of solid s grown by d along its angle-weighted vertex normals (a corner moves d along its
 * diagonal): where its walls nearly coincide with a neighbour's, they then clearly overlap. */
static int grown(tbld_context *ctx, const tbld_mesh *s, double d, tbld_mesh **out) {
  double *n = tbld__malloc(3 * s->nv + 1, sizeof(double));
  int rc = n ? tbld_mesh_vertex_normals(ctx, s, n, 3 * s->nv) : tbld__error(ctx, TBLD_ENOMEM, "out of memory");
  if (rc == TBLD_OK) rc = tbld_mesh_append(ctx, s, NULL, 0, out);
  if (rc == TBLD_OK) tbld__mesh_changed(*out);
  for (size_t v = 0; rc == TBLD_OK && v < s->nv; v++) {
    double *q = n + 3 * v;
    tbld__normalize(q);
    for (int k = 0; k < 3; k++) (*out)->xyz[3 * v + k] += d * q[k];
  }
  free(n);
  return rc;
}

static int union_range(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, tbld_mesh **out, size_t *moved);

/* Solid i of group g joined to *x (NULL: none yet): as it is, else grown by gap, else left out with a warning
 * (once: a solid left out is passed over when its range is joined again). *moved: vertex copies in *x. */
static int add_one(tbld_context *ctx, groups *G, size_t g, size_t i, tbld_mesh **x, size_t *moved) {
  const tbld_mesh *s = G->solid[G->goff[g] + i];
  uint8_t *fate = G->fate + G->goff[g] + i;
  if (*fate == 2) return TBLD_OK;
  if (!*x) return tbld_mesh_append(ctx, s, NULL, 0, x); /* a copy */
  tbld_mesh *u = NULL;
  size_t more = 0;
  int rc = join(ctx, G, g, *x, s, &u, &more);
  if (rc == TBLD_OK && !u) { /* walls that nearly coincide: made to overlap clearly */
    tbld_mesh *big = NULL;
    rc = grown(ctx, s, G->gap, &big);
    if (rc == TBLD_OK) rc = join(ctx, G, g, *x, big, &u, &more);
    tbld_mesh_free(big);
    if (u) *fate = 1;
  }
  if (rc == TBLD_OK && u) {
    *moved += more;
    tbld_mesh_free(*x), *x = u;
  } else if (rc == TBLD_OK) {
    *fate = 2;
    memo_forget(G, g, i);
    char name[320];
    tbld__log(ctx, TBLD_LOG_WARNING, "solid union: %s left out: joined to the solids it overlaps it gives a defect "
              "(walls that nearly coincide)", who(G->o, G->gsol[G->goff[g] + i], object_of(s), name, sizeof name));
  }
  return rc;
}

static int add_joined(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, tbld_mesh **x, size_t *moved,
                      tbld_mesh *y, size_t my);

/* The solids [lo, hi) of group g joined to *x: their union at once, else (the join is not valid: rounding
 * where walls nearly coincide) each half in turn, down to single solids. */
static int add_range(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, tbld_mesh **x, size_t *moved) {
  if (hi - lo == 1) return add_one(ctx, G, g, lo, x, moved);
  if (!*x) return union_range(ctx, G, g, lo, hi, x, moved);
  tbld_mesh *y = NULL;
  size_t my = 0;
  int rc = union_range(ctx, G, g, lo, hi, &y, &my);
  return rc == TBLD_OK ? add_joined(ctx, G, g, lo, hi, x, moved, y, my) : rc;
}

/* y (taken; NULL: all left out), the union of solids [lo, hi) with my vertex copies, joined to *x (not NULL):
 * as a whole, else each half of [lo, hi) in turn. */
static int add_joined(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, tbld_mesh **x, size_t *moved,
                      tbld_mesh *y, size_t my) {
  tbld_mesh *u = NULL;
  size_t mid = lo + (hi - lo) / 2, more = 0;
  int rc = y ? join(ctx, G, g, *x, y, &u, &more) : TBLD_OK;
  tbld_mesh_free(y);
  if (rc == TBLD_OK && (u || !y)) {
    if (u) tbld_mesh_free(*x), *x = u, *moved += my + more;
    return TBLD_OK;
  }
  if (rc == TBLD_OK) rc = add_range(ctx, G, g, lo, mid, x, moved);
  if (rc == TBLD_OK) rc = add_range(ctx, G, g, mid, hi, x, moved);
  return rc;
}

/* The union of solids [lo, hi) of group g (NULL when all are left out): the first half's, the second's added. */
static int union_range(tbld_context *ctx, groups *G, size_t g, size_t lo, size_t hi, tbld_mesh **out, size_t *moved) {
  *out = NULL;
  *moved = 0;
  if (hi - lo == 1) return add_one(ctx, G, g, lo, out, moved);
  size_t at = memo_at(G, g, lo, hi), mid = lo + (hi - lo) / 2;
  if (G->memo_moved[at] != SIZE_MAX) return *moved = G->memo_moved[at], copy_checked(ctx, G->memo[at], out);
  int rc = union_range(ctx, G, g, lo, mid, out, moved);
  if (rc == TBLD_OK) rc = add_range(ctx, G, g, mid, hi, out, moved);
  if (rc == TBLD_OK) rc = memo_keep(ctx, G, g, lo, hi, *out, *moved);
  if (rc != TBLD_OK) tbld_mesh_free(*out), *out = NULL;
  return rc;
}

/* A large group's union_range as a tree of halves TREE_DEPTH deep (the same halves, so the same result), each
 * level's nodes on the worker threads, from the leaves up: node k's children are 2k + 1 and 2k + 2. */
enum { TREE_DEPTH = 3, TREE_NODES = (2 << TREE_DEPTH) - 1, TREE_MIN = 4 };

typedef struct {
  groups *G;
  size_t g, depth;            /* the level being made */
  size_t lo[TREE_NODES], hi[TREE_NODES];
  tbld_mesh *u[TREE_NODES];
  size_t moved[TREE_NODES];
} tree;

static int inner(const tree *T, size_t k, size_t depth) { return depth < TREE_DEPTH && T->hi[k] - T->lo[k] >= TREE_MIN; }

/* Node i of the level being made: a leaf's union_range, or an inner node's children joined as union_range does. */
static int tree_node(tbld_context *ctx, size_t i, void *user) {
  tree *T = user;
  size_t k = ((size_t)1 << T->depth) - 1 + i, a = 2 * k + 1, b = a + 1;
  if (T->hi[k] <= T->lo[k]) return TBLD_OK; /* below a leaf */
  if (!inner(T, k, T->depth)) return union_range(ctx, T->G, T->g, T->lo[k], T->hi[k], &T->u[k], &T->moved[k]);
  T->u[k] = T->u[a], T->moved[k] = T->moved[a], T->u[a] = NULL;
  tbld_mesh *y = T->u[b];
  T->u[b] = NULL;
  int rc = TBLD_OK;
  if (T->u[k]) rc = add_joined(ctx, T->G, T->g, T->lo[b], T->hi[b], &T->u[k], &T->moved[k], y, T->moved[b]);
  else T->u[k] = y, T->moved[k] = T->moved[b]; /* all of the first half left out */
  if (rc == TBLD_OK) rc = memo_keep(ctx, T->G, T->g, T->lo[k], T->hi[k], T->u[k], T->moved[k]);
  if (rc != TBLD_OK) tbld_mesh_free(T->u[k]), T->u[k] = NULL;
  return rc;
}

/* Group g's union with its halves on the worker threads (and its top joins' own work on them). */
static int union_tree(tbld_context *ctx, groups *G, size_t g, double lo, double hi) {
  tree *T = tbld__calloc(1, sizeof *T);
  if (!T) return tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
  T->G = G, T->g = g, T->lo[0] = 0, T->hi[0] = G->goff[g + 1] - G->goff[g];
  for (size_t d = 0, k = 0; d < TREE_DEPTH; d++)
    for (size_t i = 0; i < ((size_t)1 << d); i++, k++) {
      size_t mid = T->lo[k] + (T->hi[k] - T->lo[k]) / 2;
      size_t a = 2 * k + 1, b = a + 1;
      T->lo[a] = T->lo[k], T->hi[a] = mid, T->lo[b] = mid, T->hi[b] = T->hi[k];
      if (!inner(T, k, d)) T->lo[a] = T->hi[a] = T->lo[b] = T->hi[b] = 0; /* a leaf: nothing below it */
    }
  int rc = TBLD_OK;
  for (size_t d = TREE_DEPTH + 1; d-- > 0 && rc == TBLD_OK;) {
    T->depth = d;
    double f = (double)(TREE_DEPTH - d) / (TREE_DEPTH + 1);
    tbld__progress_jobs(ctx, lo + (hi - lo) * f, lo + (hi - lo) * (f + 1.0 / (TREE_DEPTH + 1)));
    rc = tbld__parallel(ctx, (size_t)1 << d, tree_node, T);
  }
  if (rc == TBLD_OK) G->result[g] = T->u[0], G->moved[g] = T->moved[0], T->u[0] = NULL;
  for (size_t k = 0; k < TREE_NODES; k++) tbld_mesh_free(T->u[k]);
  memo_free(G, g);
  free(T);
  return rc;
}

enum { BIG_GROUP = 64 }; /* solids: such a group is made as a tree on the worker threads, after the others */

static int big(const groups *G, size_t g) { return G->goff[g + 1] - G->goff[g] >= G->big; }

/* Group g's union (made with code rc), its joins checked near their cuts, checked once in full; when that
 * fails, or a join's U* failed (rc UNSURE), *again: the group is to be made again with every join checked in
 * full (its fates and memo cleared). */
static int check_group(tbld_context *ctx, groups *G, size_t g, int rc, int *again) {
  *again = 0;
  int ok = 0;
  if (rc == TBLD_OK && (G->strict[g] || !G->result[g])) return TBLD_OK;
  if (rc == TBLD_OK) rc = solid_ok(ctx, G->result[g], &ok, NULL);
  if ((rc != TBLD_OK && rc != UNSURE) || (rc == TBLD_OK && ok)) return rc;
  tbld__log(ctx, TBLD_LOG_DEBUG, "solid union: group %zu, its joins checked near their cuts, is not valid: made again "
            "with every join checked in full", g);
  tbld_mesh_free(G->result[g]), G->result[g] = NULL, G->moved[g] = 0;
  memset(G->fate + G->goff[g], 0, G->goff[g + 1] - G->goff[g]);
  memo_free(G, g);
  G->strict[g] = 1, *again = 1;
  return TBLD_OK;
}

static int union_group(tbld_context *ctx, size_t g, void *user) {
  groups *G = user;
  if (big(G, g)) return TBLD_OK;
  int rc = TBLD_OK, again = 1;
  while (rc == TBLD_OK && again) {
    rc = union_range(ctx, G, g, 0, G->goff[g + 1] - G->goff[g], &G->result[g], &G->moved[g]);
    memo_free(G, g);
    rc = check_group(ctx, G, g, rc, &again);
  }
  return rc;
}

/* Every group's union: the small ones each on a worker thread, then the big ones one by one, their halves on
 * the worker threads (progress from lo to hi in proportion to the solids). */
static int union_groups(tbld_context *ctx, groups *G, size_t ngroups, double lo, double hi) {
  size_t nbig = 0, all = G->goff[ngroups], done = 0;
  for (size_t g = 0; g < ngroups; g++)
    if (big(G, g)) nbig += G->goff[g + 1] - G->goff[g];
  double f = lo + (hi - lo) * (double)(all - nbig) / (double)(all ? all : 1);
  tbld__progress_jobs(ctx, lo, f);
  int rc = tbld__parallel(ctx, ngroups, union_group, G);
  for (size_t g = 0; g < ngroups && rc == TBLD_OK; g++) {
    if (!big(G, g)) continue;
    size_t n = G->goff[g + 1] - G->goff[g];
    double a = f + (hi - f) * (double)done / (double)nbig, b = f + (hi - f) * (double)(done + n) / (double)nbig;
    for (int again = 1; rc == TBLD_OK && again;) {
      rc = check_group(ctx, G, g, union_tree(ctx, G, g, a, b), &again);
    }
    done += n;
  }
  return rc;
}

typedef struct {
  double x;
  size_t s;
} keyed;

static int cmp_keyed(const void *a, const void *b) {
  const keyed *p = a, *q = b;
  return p->x < q->x ? -1 : p->x > q->x ? 1 : p->s < q->s ? -1 : p->s > q->s;
}

/* All the meshes m[0..n) in one (no welding: they are apart). NULL on OOM. */
static tbld_mesh *concat(tbld_mesh *const *m, size_t n) {
  size_t nv = 0, nt = 0;
  for (size_t i = 0; i < n; i++) nv += m[i] ? m[i]->nv : 0, nt += m[i] ? m[i]->nt : 0;
  tbld_mesh *c = nv <= UINT32_MAX ? tbld__mesh_alloc(nv, nt) : NULL;
  if (!c) return NULL;
  size_t v = 0, t = 0;
  for (size_t i = 0; i < n; i++) {
    if (!m[i]) continue; /* a group whose every solid was left out */
    memcpy(c->xyz + 3 * v, m[i]->xyz, 3 * m[i]->nv * sizeof(double));
    for (size_t k = 0; k < 3 * m[i]->nt; k++) c->tri[3 * t + k] = m[i]->tri[k] + (uint32_t)v;
    tbld__faces_copy(c, t, m[i], 0, m[i]->nt);
    v += m[i]->nv, t += m[i]->nt;
  }
  return c;
}

static int union_body(tbld_context *ctx, const tbld_mesh *solids, const tbld_union_options *opts, tbld_mesh **out,
                      tbld_union_report *report) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, solids, "solids is NULL");
  tbld_union_options o;
  if (tbld__take_union_options(ctx, opts, &o) != TBLD_OK || tbld__check_union_report(ctx, report) != TBLD_OK)
    return TBLD_EINVAL;
  if (!(o.touch_gap > 0) || !isfinite(o.touch_gap) || !(o.repair_alpha >= 0) || !isfinite(o.repair_alpha) ||
      !(o.repair_offset > 0) || !isfinite(o.repair_offset))
    return tbld__error(ctx, TBLD_EINVAL, "union options: touch_gap %g (want > 0), repair_alpha %g (want >= 0), "
                       "repair_offset %g (want > 0)", o.touch_gap, o.repair_alpha, o.repair_offset);
  tbld_union_report rep = TBLD_UNION_REPORT_INIT;
  groups G;
  memset(&G, 0, sizeof G);
  tbld__edges e;
  memset(&e, 0, sizeof e);
  uint32_t *comp = tbld__malloc(solids->nt + 1, sizeof(uint32_t));
  size_t *faces = NULL, *off = NULL, *order = NULL, *up = NULL, ns = 0, nkept = 0, ngroups = 0;
  double *box = NULL;
  tbld_mesh **piece = NULL, *joined = NULL;
  int rc = comp && tbld__edges_build(solids, &e) == TBLD_OK ? TBLD_OK : TBLD_ENOMEM;
  if (rc == TBLD_OK && (ns = tbld__face_components(solids, &e, comp)) == SIZE_MAX) rc = TBLD_ENOMEM;
  /* the solids (connected pieces) as meshes of their own */
  if (rc == TBLD_OK) {
    faces = tbld__malloc(solids->nt + 1, sizeof(size_t)), off = tbld__calloc(ns + 2, sizeof(size_t));
    piece = tbld__calloc(ns + 1, sizeof(tbld_mesh *)), box = tbld__malloc(6 * ns + 1, sizeof(double));
    order = tbld__malloc(ns + 1, sizeof(size_t)), up = tbld__malloc(ns + 1, sizeof(size_t));
    if (!faces || !off || !piece || !box || !order || !up) rc = TBLD_ENOMEM;
  }
  if (rc == TBLD_OK) {
    for (size_t f = 0; f < solids->nt; f++) off[comp[f] + 2]++;
    for (size_t s = 0; s < ns; s++) off[s + 2] += off[s + 1];
    for (size_t f = 0; f < solids->nt; f++) faces[off[comp[f] + 1]++] = f;
    for (size_t s = 0; s < ns && rc == TBLD_OK; s++)
      if (!(piece[s] = tbld__mesh_subset(solids, faces + off[s], off[s + 1] - off[s], NULL))) rc = TBLD_ENOMEM;
  }
  if (rc == TBLD_ENOMEM) rc = tbld__error(ctx, rc, "solid union: out of memory splitting %zu faces", solids->nt);
  /* unfit solids repaired, or refused, or left out with a warning each */
  if (rc == TBLD_OK) rc = mend_all(ctx, &o, piece, ns, &rep);
  /* groups of solids whose boxes (grown a little) overlap: a sweep along x */
  keyed *byx = rc == TBLD_OK ? tbld__malloc(ns + 1, sizeof(keyed)) : NULL;
  if (rc == TBLD_OK && !byx) rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
  if (rc == TBLD_OK) {
    for (size_t s = 0; s < ns; s++) {
      up[s] = s;
      if (!piece[s]) continue;
      tbld__bbox(piece[s]->xyz, piece[s]->nv, box + 6 * s);
      double grow = 1e-7 * (fabs(box[6 * s]) + fabs(box[6 * s + 4]) + fabs(box[6 * s + 5]) + 1.0);
      for (int k = 0; k < 3; k++) box[6 * s + k] -= grow, box[6 * s + 3 + k] += grow;
      byx[nkept].x = box[6 * s], byx[nkept++].s = s;
    }
    qsort(byx, nkept, sizeof *byx, cmp_keyed);
    for (size_t i = 0; i < nkept; i++) {
      const double *p = box + 6 * byx[i].s;
      for (size_t j = i + 1; j < nkept && byx[j].x <= p[3]; j++) {
        const double *q = box + 6 * byx[j].s;
        if (p[1] <= q[4] && q[1] <= p[4] && p[2] <= q[5] && q[2] <= p[5]) {
          size_t x = tbld__uf_find(up, byx[i].s), y = tbld__uf_find(up, byx[j].s);
          if (x != y) up[x] = y;
        }
      }
    }
    /* groups numbered as they come along x, their solids together in x order */
    for (size_t s = 0; s < ns; s++) order[s] = SIZE_MAX;
    for (size_t i = 0; i < nkept; i++) {
      size_t r = tbld__uf_find(up, byx[i].s);
      if (order[r] == SIZE_MAX) order[r] = ngroups++;
    }
    G.goff = tbld__calloc(ngroups + 2, sizeof(size_t));
    G.gsol = tbld__malloc(nkept + 1, sizeof(size_t));
    G.solid = tbld__calloc(nkept + 1, sizeof(tbld_mesh *));
    G.result = tbld__calloc(ngroups + 1, sizeof(tbld_mesh *));
    G.moved = tbld__calloc(ngroups + 1, sizeof(size_t));
    G.fate = tbld__calloc(nkept + 1, 1);
    G.gap = o.touch_gap, G.o = &o;
    G.big = ctx->test.union_big_group > 0 ? (size_t)ctx->test.union_big_group : BIG_GROUP;
    G.memo = tbld__calloc(4 * (nkept + ngroups) + 1, sizeof(tbld_mesh *));
    G.memo_moved = tbld__malloc(4 * (nkept + ngroups) + 1, sizeof(size_t));
    G.strict = tbld__calloc(ngroups + 1, 1);
    for (size_t g = 0; G.strict && g < ngroups; g++) G.strict[g] = ctx->test.union_strict > 0;
    if (!G.goff || !G.gsol || !G.solid || !G.result || !G.moved || !G.fate || !G.memo || !G.memo_moved || !G.strict)
      rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
    for (size_t k = 0; rc == TBLD_OK && k < 4 * (nkept + ngroups); k++) G.memo_moved[k] = SIZE_MAX;
  }
  if (rc == TBLD_OK) {
    for (size_t i = 0; i < nkept; i++) G.goff[order[tbld__uf_find(up, byx[i].s)] + 2]++;
    for (size_t g = 0; g < ngroups; g++) {
      size_t n = G.goff[g + 2];
      if (n > 1) rep.groups++, rep.joined += n;
      G.goff[g + 2] += G.goff[g + 1];
    }
    for (size_t i = 0; i < nkept; i++) {
      size_t at = G.goff[order[tbld__uf_find(up, byx[i].s)] + 1]++;
      G.gsol[at] = byx[i].s, G.solid[at] = piece[byx[i].s], piece[byx[i].s] = NULL;
    }
    rc = union_groups(ctx, &G, ngroups, 0.4, 0.98);
      if (rc != TBLD_OK) {
      char why[TBLD_ERRMSG_MAX];
      snprintf(why, sizeof why, "%s", tbld_context_errmsg(ctx));
      rc = tbld__error(ctx, rc, "solid union: %s", why);
    }
  }
  for (size_t g = 0; rc == TBLD_OK && g < ngroups; g++) rep.separated += G.moved[g];
  for (size_t i = 0; rc == TBLD_OK && i < nkept; i++) rep.grown += G.fate[i] == 1, rep.not_joined += G.fate[i] == 2;
  if (rc == TBLD_OK && ngroups && !(joined = concat(G.result, ngroups)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
  if (rc == TBLD_OK && !joined && !(joined = tbld__mesh_alloc(0, 0)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
  if (rc == TBLD_OK) {
    rep.solids = ns;
    tbld__edges e2;
    uint32_t *c2 = tbld__malloc(joined->nt + 1, sizeof(uint32_t));
    if (!c2 || tbld__edges_build(joined, &e2) != TBLD_OK) rc = tbld__error(ctx, TBLD_ENOMEM, "solid union: out of memory");
    else {
      rep.pieces = joined->nt ? tbld__face_components(joined, &e2, c2) : 0;
      tbld__edges_free(&e2);
    }
    free(c2);
  }
  if (rc == TBLD_OK) {
    *out = joined, joined = NULL;
    tbld__give_union_report(report, &rep);
    tbld__log(ctx, TBLD_LOG_INFO, "solid union: %zu solids (%zu unfit repaired, %zu left out), %zu in %zu overlapping groups joined (%zu "
              "of them grown by %g to overlap clearly, %zu left out) -> %zu pieces; %zu vertex copies where solids touch "
              "along an edge or at a corner", rep.solids, rep.repaired, rep.left_out, rep.joined, rep.groups, rep.grown, o.touch_gap,
              rep.not_joined, rep.pieces, rep.separated);
  }
  tbld_mesh_free(joined);
  for (size_t s = 0; piece && s < ns; s++) tbld_mesh_free(piece[s]);
  for (size_t i = 0; G.solid && i < nkept; i++) tbld_mesh_free(G.solid[i]);
  for (size_t g = 0; G.result && g < ngroups; g++) tbld_mesh_free(G.result[g]);
  for (size_t g = 0; G.memo && g < ngroups; g++) memo_free(&G, g);
  free(G.goff), free(G.gsol), free(G.moved), free(G.fate), free(G.solid), free(G.result), free(byx);
  free(G.memo), free(G.memo_moved), free(G.strict);
  free(comp), free(faces), free(off), free(order), free(up), free(box), free(piece);
  tbld__edges_free(&e);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_solids_union(tbld_context *ctx, const tbld_mesh *solids, const tbld_union_options *opts, tbld_mesh **out,
                      tbld_union_report *report) {
  return TBLD__STAGE(ctx, "union", union_body(ctx, solids, opts, out, report));
}
