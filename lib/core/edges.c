/* Diffraction edges: the edges where two faces of a shell meet at an angle, with both faces' normals, labels
 * and materials and the air's wedge angle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "geom.h"
#include "topo.h"
#include "versioned.h"

struct tbld_edges {
  size_t n;
  tbld_edge *e;
};

/* The edge of half-edges a (in face[0], from v[0] to v[1]) and b: both faces, their normals, the wedge. */
static void make_edge(const tbld_mesh *m, uint32_t a, uint32_t b, tbld_edge *E) {
  E->v[0] = tbld__he_from(m, a), E->v[1] = tbld__he_to(m, a);
  E->face[0] = a / 3, E->face[1] = b / 3;
  for (int k = 0; k < 2; k++) {
    memcpy(E->p[k], m->xyz + 3 * (size_t)E->v[k], sizeof E->p[k]);
    tbld__tri_normal(m, E->face[k], E->normal[k]);
    E->label[k] = m->label[E->face[k]];
    E->material[k] = (uint8_t)tbld__face_material(m, E->face[k]);
  }
  double c[3], d[3] = {E->p[1][0] - E->p[0][0], E->p[1][1] - E->p[0][1], E->p[1][2] - E->p[0][2]};
  tbld__cross(E->normal[0], E->normal[1], c);
  double turn = atan2(tbld__norm(c), tbld__dot(E->normal[0], E->normal[1])) * 180.0 / 3.14159265358979323846;
  E->wedge_deg = tbld__dot(c, d) > 0 ? 180.0 + turn : 180.0 - turn; /* convex: the normals turn along the edge */
}

static int edges_body(tbld_context *ctx, const tbld_mesh *m, const tbld_edges_options *opts, tbld_edges **out) {
  tbld_edges_options o;
  if (tbld__take_edges_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  if (!(o.min_turn_deg >= 0 && o.min_turn_deg < 180))
    return tbld__error(ctx, TBLD_EINVAL, "edges: min_turn_deg %g is not in [0, 180)", o.min_turn_deg);
  tbld__edges e;
  if (tbld__edges_build(m, &e) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "edges: out of memory");
  tbld_edges *r = calloc(1, sizeof *r);
  size_t cap = 0;
  int rc = r ? TBLD_OK : TBLD_ENOMEM;
  for (size_t k = 0; rc == TBLD_OK && k < e.nedges; k++) {
    size_t n = e.start[k + 1] - e.start[k];
    const tbld__hekey *h = e.he + e.start[k];
    if (n == 1) continue; /* a border */
    uint32_t a = h[0].he, b = n == 2 ? h[1].he : 0;
    if (n > 2 || tbld__he_from(m, a) == tbld__he_from(m, b)) {
      uint32_t u = tbld__he_from(m, a), v = tbld__he_to(m, a);
      rc = tbld__error(ctx, TBLD_ENONMANIFOLD, "edges: edge %u-%u %s", u, v,
                       n > 2 ? "has more than two faces" : "runs the same way in both its faces");
      break;
    }
    if (a / 3 > b / 3) { /* face[0] is the lower face */
      uint32_t t = a;
      a = b, b = t;
    }
    tbld_edge E;
    make_edge(m, a, b, &E);
    if (!(fabs(E.wedge_deg - 180.0) > o.min_turn_deg)) continue;
    if (!tbld__grow((void **)&r->e, &cap, r->n + 1, sizeof *r->e)) rc = TBLD_ENOMEM;
    else r->e[r->n++] = E;
  }
  tbld__edges_free(&e);
  if (rc == TBLD_ENOMEM) rc = tbld__error(ctx, rc, "edges: out of memory");
  if (rc != TBLD_OK) {
    tbld_edges_free(r);
    return rc;
  }
  *out = r;
  return TBLD_OK;
}

static int by_first_face(const void *x, const void *y) {
  const tbld_edge *a = x, *b = y;
  if (a->face[0] != b->face[0]) return a->face[0] < b->face[0] ? -1 : 1;
  return a->face[1] < b->face[1] ? -1 : a->face[1] > b->face[1];
}

int tbld_mesh_edges(tbld_context *ctx, const tbld_mesh *mesh, const tbld_edges_options *opts, tbld_edges **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  int rc = edges_body(ctx, mesh, opts, out);
  if (rc != TBLD_OK) return rc;
  if ((*out)->n > 1) qsort((*out)->e, (*out)->n, sizeof *(*out)->e, by_first_face);
  return tbld__ok(ctx);
}

size_t tbld_edges_count(tbld_context *ctx, const tbld_edges *edges) {
  (void)ctx;
  return edges ? edges->n : 0;
}

const tbld_edge *tbld_edges_items(tbld_context *ctx, const tbld_edges *edges) {
  (void)ctx;
  return edges && edges->n ? edges->e : NULL;
}

void tbld_edges_free(tbld_edges *edges) {
  if (!edges) return;
  free(edges->e);
  free(edges);
}
