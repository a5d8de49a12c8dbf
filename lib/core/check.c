/* tbld_mesh_check: topology, exact geometry tests (via the shim), quality and measures; JSON rendering. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../shim/shim.h"
#include "geom.h"
#include "select.h"
#include "selfint.h"
#include "strbuf.h"
#include "topo.h"
#include "versioned.h"

#define VALUE(x, user) (x)
TBLD__SELECT(select_double, double, VALUE)
/* k-th smallest of a[0..n) (reorders a). */
static double kth(double *a, size_t n, size_t k) {
  select_double(a, n, k, NULL);
  return a[k];
}

typedef struct { uint32_t v[3], f; } fkey;
static int fkey_cmp(const void *a, const void *b) {
  const fkey *x = a, *y = b;
  for (int k = 0; k < 3; k++)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return x->f < y->f ? -1 : x->f > y->f;
}

static int duplicates(const tbld_mesh *m, tbld_check_report *r) {
  fkey *k = tbld__malloc(m->nt, sizeof *k);
  if (!k) return TBLD_ENOMEM;
  for (size_t f = 0; f < m->nt; f++) {
    uint32_t a = m->tri[3 * f], b = m->tri[3 * f + 1], c = m->tri[3 * f + 2], t;
    if (a > b) { t = a; a = b; b = t; }
    if (b > c) { t = b; b = c; c = t; }
    if (a > b) { t = a; a = b; b = t; }
    k[f].v[0] = a; k[f].v[1] = b; k[f].v[2] = c; k[f].f = (uint32_t)f;
  }
  qsort(k, m->nt, sizeof *k, fkey_cmp);
  for (size_t i = 1; i < m->nt; i++)
    if (!memcmp(k[i].v, k[i - 1].v, sizeof k[i].v)) {
      if (r->duplicate_faces++ == 0) {
        r->ex_duplicate_face[0] = k[i - 1].f;
        r->ex_duplicate_face[1] = k[i].f;
      }
    }
  free(k);
  return TBLD_OK;
}

typedef struct { uint32_t other, local; } fanpair;
static uint32_t lfind(uint32_t *p, uint32_t x) {
  while (p[x] != x) x = p[x] = p[p[x]];
  return x;
}

/* Vertices whose incident faces form more than one fan (connected through edges incident to the vertex). */
static int bowties(const tbld_mesh *m, tbld_check_report *r) {
  size_t *start = tbld__calloc(m->nv + 1, sizeof *start);
  uint32_t *vf = tbld__malloc(3 * m->nt, sizeof *vf);
  if (!start || !vf) {
    free(start);
    free(vf);
    return TBLD_ENOMEM;
  }
  for (size_t i = 0; i < 3 * m->nt; i++) start[m->tri[i] + 1]++;
  for (size_t v = 0; v < m->nv; v++) start[v + 1] += start[v];
  size_t *fill = tbld__malloc(m->nv + 1, sizeof *fill);
  if (!fill) {
    free(start);
    free(vf);
    return TBLD_ENOMEM;
  }
  memcpy(fill, start, (m->nv + 1) * sizeof *fill);
  for (size_t i = 0; i < 3 * m->nt; i++) vf[fill[m->tri[i]]++] = (uint32_t)(i / 3);
  free(fill);
  size_t maxdeg = 0;
  for (size_t v = 0; v < m->nv; v++)
    if (start[v + 1] - start[v] > maxdeg) maxdeg = start[v + 1] - start[v];
  fanpair *pairs = tbld__malloc(2 * maxdeg, sizeof *pairs);
  uint32_t *par = tbld__malloc(maxdeg, sizeof *par);
  if (!pairs || !par) {
    free(pairs);
    free(par);
    free(start);
    free(vf);
    return TBLD_ENOMEM;
  }
  for (size_t v = 0; v < m->nv; v++) {
    size_t deg = start[v + 1] - start[v];
    if (deg < 2) continue;
    size_t np = 0;
    for (size_t j = 0; j < deg; j++) {
      const uint32_t *t = m->tri + 3 * (size_t)vf[start[v] + j];
      par[j] = (uint32_t)j;
      for (int c = 0; c < 3; c++)
        if (t[c] != v) pairs[np++] = (fanpair){t[c], (uint32_t)j};
    }
    /* insertion sort by other vertex: fans are small */
    for (size_t i = 1; i < np; i++) {
      fanpair x = pairs[i];
      size_t j = i;
      while (j > 0 && pairs[j - 1].other > x.other) {
        pairs[j] = pairs[j - 1];
        j--;
      }
      pairs[j] = x;
    }
    for (size_t i = 1; i < np; i++)
      if (pairs[i].other == pairs[i - 1].other) {
        uint32_t a = lfind(par, pairs[i].local), b = lfind(par, pairs[i - 1].local);
        if (a != b) par[a] = b;
      }
    size_t fans = 0;
    for (size_t j = 0; j < deg; j++) fans += lfind(par, (uint32_t)j) == j;
    if (fans > 1 && r->nonmanifold_vertices++ == 0) r->ex_nonmanifold_vertex = (uint32_t)v;
  }
  free(pairs);
  free(par);
  free(start);
  free(vf);
  return TBLD_OK;
}

static void measures(const tbld_mesh *m, const uint8_t *deg, double *angles, size_t *nang, tbld_check_report *r) {
  double c0[3] = {0, 0, 0};
  if (m->nv) {
    tbld__bbox(m->xyz, m->nv, r->bbox);
    for (int k = 0; k < 3; k++) c0[k] = 0.5 * (r->bbox[k] + r->bbox[k + 3]);
  }
  double area = 0, vol = 0;
  size_t na = 0;
  for (size_t f = 0; f < m->nt; f++) {
    area += tbld__tri_area(m, f);
    double a[3], b[3], c[3], bc[3];
    tbld__sub(tbld__vtx(m, f, 0), c0, a);
    tbld__sub(tbld__vtx(m, f, 1), c0, b);
    tbld__sub(tbld__vtx(m, f, 2), c0, c);
    tbld__cross(b, c, bc);
    vol += tbld__dot(a, bc) / 6.0;
    if (deg[f]) continue;
    double ang[3];
    tbld__tri_angles(m, f, ang);
    for (int k = 0; k < 3; k++) angles[na++] = ang[k] * (180.0 / 3.14159265358979323846);
    r->slivers += angles[na - 1] < TBLD_SLIVER_DEG || angles[na - 2] < TBLD_SLIVER_DEG || angles[na - 3] < TBLD_SLIVER_DEG;
  }
  r->area = area;
  r->signed_volume = vol;
  *nang = na;
}

/* A mesh's last full check (self-intersections counted up to max). */
struct tbld__verdict {
  uint64_t max;
  tbld_check_report report;
};

/* The report kept with m for these options into *r: 1, or 0 when there is none. */
static int cached(const tbld_mesh *m, const tbld_check_options *o, tbld_check_report *r) {
  const struct tbld__verdict *v = __atomic_load_n(&m->verdict, __ATOMIC_ACQUIRE);
  if (!v || !o->self_intersections || v->max != o->max_intersections) return 0;
  *r = v->report;
  return 1;
}

/* Keeps report r with m (the first one stays when two threads check m at once; a lack of memory keeps none). */
static void keep(const tbld_mesh *m, const tbld_check_options *o, const tbld_check_report *r) {
  struct tbld__verdict *v = o->self_intersections ? malloc(sizeof *v) : NULL, *none = NULL;
  if (!v) return;
  v->max = o->max_intersections, v->report = *r;
  tbld_mesh *w = (tbld_mesh *)m; /* the verdict is no part of the mesh's value */
  if (!__atomic_compare_exchange_n(&w->verdict, &none, v, 0, __ATOMIC_ACQ_REL, __ATOMIC_ACQUIRE)) free(v);
}

void tbld__mesh_keep_verdict(const tbld_mesh *from, tbld_mesh *to) {
  const struct tbld__verdict *v = __atomic_load_n(&from->verdict, __ATOMIC_ACQUIRE);
  tbld_check_options o = TBLD_CHECK_OPTIONS_INIT;
  if (!v) return;
  o.max_intersections = v->max;
  keep(to, &o, &v->report);
}

static int check_run(tbld_context *ctx, const tbld_mesh *m, const tbld_check_options *opts,
                     tbld_check_report *report) {
  tbld_check_options o;
  if (tbld__check_check_report(ctx, report) != TBLD_OK || tbld__take_check_options(ctx, opts, &o) != TBLD_OK)
    return TBLD_EINVAL;
  tbld_check_report known;
  if (cached(m, &o, &known)) { /* checked before, and unchanged since */
    tbld__give_check_report(report, &known);
    return tbld__ok(ctx);
  }
  tbld_check_report full = TBLD_CHECK_REPORT_INIT, *r = &full; /* given back at the caller's version */
  r->ex_nonmanifold_edge[0] = r->ex_nonmanifold_edge[1] = TBLD_NONE;
  r->ex_nonmanifold_vertex = r->ex_degenerate_face = TBLD_NONE;
  r->ex_inconsistent_edge[0] = r->ex_inconsistent_edge[1] = TBLD_NONE;
  r->ex_duplicate_face[0] = r->ex_duplicate_face[1] = TBLD_NONE;
  r->ex_intersection[0] = r->ex_intersection[1] = TBLD_NONE;
  r->ex_tjunction[0] = r->ex_tjunction[1] = r->ex_tjunction[2] = TBLD_NONE;
  r->vertices = m->nv;
  r->triangles = m->nt;

  int rc = TBLD_OK;
  tbld__edges e = {0};
  uint8_t *deg = tbld__calloc(m->nt, 1);
  double *angles = tbld__malloc(m->nt, 3 * sizeof(double));
  uint32_t *comp = tbld__malloc(m->nt, sizeof *comp);
  unsigned char *refd = tbld__calloc(m->nv, 1), *onb = tbld__calloc(m->nv, 1);
  uint32_t *bverts = NULL, *bedges = NULL;
  if (!deg || !angles || !comp || !refd || !onb) goto oom;
  if (tbld__edges_build(m, &e) != TBLD_OK) goto oom;
  r->edges = e.nedges;
  size_t nb = 0;
  for (size_t k = 0; k < e.nedges; k++) {
    size_t s = e.start[k], c = e.start[k + 1] - s;
    uint32_t u = (uint32_t)(e.he[s].key >> 32), v = (uint32_t)e.he[s].key;
    if (c == 1) {
      r->boundary_edges++;
      nb++;
    } else if (c > 2) {
      if (r->nonmanifold_edges++ == 0) {
        r->ex_nonmanifold_edge[0] = u;
        r->ex_nonmanifold_edge[1] = v;
      }
    } else if (tbld__he_from(m, e.he[s].he) == tbld__he_from(m, e.he[s + 1].he)) {
      if (r->inconsistent_edges++ == 0) {
        r->ex_inconsistent_edge[0] = u;
        r->ex_inconsistent_edge[1] = v;
      }
    }
  }
  for (size_t i = 0; i < 3 * m->nt; i++) refd[m->tri[i]] = 1;
  for (size_t v = 0; v < m->nv; v++) r->unreferenced_vertices += !refd[v];
  if (duplicates(m, r) != TBLD_OK || bowties(m, r) != TBLD_OK) goto oom;
  /* loops counted as connected pieces of the boundary graph: on a valid mesh the same as the ordered
   * walks of tbld_mesh_boundary_loops, and on a broken one what independent checkers report */
  {
    uint32_t *par = tbld__malloc(m->nv, sizeof *par);
    if (!par) goto oom;
    for (size_t v = 0; v < m->nv; v++) par[v] = (uint32_t)v;
    for (size_t k = 0; k < e.nedges; k++)
      if (e.start[k + 1] - e.start[k] == 1) {
        uint32_t a = lfind(par, (uint32_t)(e.he[e.start[k]].key >> 32)), b = lfind(par, (uint32_t)e.he[e.start[k]].key);
        if (a != b) par[a] = b;
        onb[e.he[e.start[k]].key >> 32] = onb[(uint32_t)e.he[e.start[k]].key] = 1;
      }
    for (size_t v = 0; v < m->nv; v++) r->boundary_loops += onb[v] && lfind(par, (uint32_t)v) == v;
    free(par);
    memset(onb, 0, m->nv);
  }
  size_t nc = tbld__face_components(m, &e, comp);
  if (nc == SIZE_MAX) goto oom;
  r->components = nc;

  if ((rc = tbld__progress(ctx, 0.2)) != TBLD_OK) goto out;
  if ((rc = tbld_shim_degenerate_faces(ctx, m->xyz, m->tri, m->nt, deg)) != TBLD_OK) goto out;
  for (size_t f = 0; f < m->nt; f++)
    if (deg[f] && r->degenerate_faces++ == 0) r->ex_degenerate_face = (uint32_t)f;

  /* T-junctions: boundary vertices against boundary edges (open chains: more vertices than edges) */
  bverts = tbld__malloc(2 * nb + 1, sizeof *bverts);
  bedges = tbld__malloc(nb + 1, 2 * sizeof *bedges);
  if (!bverts || !bedges) goto oom;
  size_t nbv = 0, nbe = 0;
  for (size_t k = 0; k < e.nedges; k++)
    if (e.start[k + 1] - e.start[k] == 1) {
      uint32_t u = (uint32_t)(e.he[e.start[k]].key >> 32), v = (uint32_t)e.he[e.start[k]].key;
      bedges[2 * nbe] = u;
      bedges[2 * nbe + 1] = v;
      nbe++;
      if (!onb[u]) { onb[u] = 1; bverts[nbv++] = u; }
      if (!onb[v]) { onb[v] = 1; bverts[nbv++] = v; }
    }
  if (nbe && (rc = tbld_shim_tjunctions(ctx, m->xyz, bverts, nbv, bedges, nbe, &r->tjunctions, r->ex_tjunction)) != TBLD_OK)
    goto out;

  if (o.self_intersections) {
    if ((rc = tbld__progress(ctx, 0.3)) != TBLD_OK) goto out;
    tbld_shim_si si;
    tbld__progress_jobs(ctx, 0.3, 0.95);
    rc = tbld__self_intersections(ctx, m->xyz, m->nv, m->tri, m->nt, deg, o.max_intersections, &si);
    if (rc != TBLD_OK) goto out;
    r->self_intersections = si.pairs;
    r->self_intersections_checked = si.stopped ? 2 : 1;
    r->ex_intersection[0] = si.first[0];
    r->ex_intersection[1] = si.first[1];
  }

  size_t na = 0;
  measures(m, deg, angles, &na, r);
  if (na) {
    double mn = angles[0];
    for (size_t i = 1; i < na; i++) if (angles[i] < mn) mn = angles[i];
    r->min_angle_deg = mn;
    r->median_angle_deg = kth(angles, na, na / 2);
  }
  r->valid = r->nonmanifold_edges == 0 && r->nonmanifold_vertices == 0 && r->inconsistent_edges == 0 &&
             r->degenerate_faces == 0 && r->duplicate_faces == 0 && r->self_intersections == 0 &&
             r->tjunctions == 0;
  r->closed = r->valid && r->boundary_edges == 0 && m->nt > 0;
  r->single_border = r->valid && r->boundary_loops == 1;
  keep(m, &o, r);
  rc = tbld__ok(ctx);
  goto out;
oom:
  rc = tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_check: out of memory for %zu vertices, %zu triangles", m->nv, m->nt);
out:
  tbld__give_check_report(report, r);
  tbld__edges_free(&e);
  free(deg);
  free(angles);
  free(comp);
  free(refd);
  free(onb);
  free(bverts);
  free(bedges);
  return rc;
}

int tbld_mesh_check(tbld_context *ctx, const tbld_mesh *m, const tbld_check_options *opts,
                    tbld_check_report *report) {
  TBLD_CHECK_ARG(ctx, m && report, "mesh or report is NULL");
  return TBLD__STAGE(ctx, "check", check_run(ctx, m, opts, report));
}

static void defect(tbld__strbuf *b, int *first, const char *kind, uint64_t count, const char *what,
                   const uint32_t *ex, int nex) {
  if (!count) return;
  tbld__sb_printf(b, "%s{\"kind\":\"%s\",\"count\":%llu,\"example\":{\"%s\":[", *first ? "" : ",", kind,
                  (unsigned long long)count, what);
  for (int i = 0; i < nex; i++) tbld__sb_printf(b, "%s%u", i ? "," : "", ex[i]);
  tbld__sb_printf(b, "]}}");
  *first = 0;
}

int tbld_check_report_json(tbld_context *ctx, const tbld_check_report *report, char **out) {
  TBLD_CHECK_ARG(ctx, report && out, "report or out is NULL");
  *out = NULL;
  tbld_check_report full, *r = &full; /* the fields of the caller's version, the defaults for the rest */
  if (tbld__take_check_report(ctx, report, &full) != TBLD_OK) return TBLD_EINVAL;
  tbld__strbuf b = {0};
  const char *si = r->self_intersections_checked == 0 ? "false" : r->self_intersections_checked == 2 ? "\"stopped at limit\"" : "true";
#define U(x) (unsigned long long)(x)
  tbld__sb_printf(&b,
                  "{\"vertices\":%llu,\"triangles\":%llu,\"edges\":%llu,\"unreferenced_vertices\":%llu,"
                  "\"boundary_edges\":%llu,\"boundary_loops\":%llu,\"nonmanifold_edges\":%llu,"
                  "\"nonmanifold_vertices\":%llu,\"inconsistent_edges\":%llu,\"degenerate_faces\":%llu,"
                  "\"duplicate_faces\":%llu,\"self_intersections\":%llu,\"self_intersections_checked\":%s,"
                  "\"tjunctions\":%llu,\"components\":%llu,\"slivers\":%llu,",
                  U(r->vertices), U(r->triangles), U(r->edges), U(r->unreferenced_vertices), U(r->boundary_edges),
                  U(r->boundary_loops), U(r->nonmanifold_edges), U(r->nonmanifold_vertices),
                  U(r->inconsistent_edges), U(r->degenerate_faces), U(r->duplicate_faces),
                  U(r->self_intersections), si, U(r->tjunctions), U(r->components), U(r->slivers));
#undef U
  const char *names[4] = {"min_angle_deg", "median_angle_deg", "area", "signed_volume"};
  double vals[4] = {r->min_angle_deg, r->median_angle_deg, r->area, r->signed_volume};
  for (int i = 0; i < 4; i++) {
    tbld__sb_printf(&b, "\"%s\":", names[i]);
    tbld__sb_json_double(&b, vals[i]);
    tbld__sb_printf(&b, ",");
  }
  tbld__sb_printf(&b, "\"bbox\":[");
  for (int i = 0; i < 6; i++) {
    if (i) tbld__sb_printf(&b, ",");
    tbld__sb_json_double(&b, r->bbox[i]);
  }
  tbld__sb_printf(&b, "],\"valid\":%s,\"closed\":%s,\"single_border\":%s,\"defects\":[", r->valid ? "true" : "false",
                  r->closed ? "true" : "false", r->single_border ? "true" : "false");
  int first = 1;
  defect(&b, &first, "nonmanifold_edge", r->nonmanifold_edges, "vertices", r->ex_nonmanifold_edge, 2);
  defect(&b, &first, "nonmanifold_vertex", r->nonmanifold_vertices, "vertices", &r->ex_nonmanifold_vertex, 1);
  defect(&b, &first, "inconsistent_orientation", r->inconsistent_edges, "vertices", r->ex_inconsistent_edge, 2);
  defect(&b, &first, "degenerate_face", r->degenerate_faces, "faces", &r->ex_degenerate_face, 1);
  defect(&b, &first, "duplicate_face", r->duplicate_faces, "faces", r->ex_duplicate_face, 2);
  defect(&b, &first, "self_intersection", r->self_intersections, "faces", r->ex_intersection, 2);
  defect(&b, &first, "tjunction", r->tjunctions, "vertices", r->ex_tjunction, 3);
  tbld__sb_printf(&b, "]}");
  if (b.oom) {
    free(b.s);
    return tbld__error(ctx, TBLD_ENOMEM, "tbld_check_report_json: out of memory");
  }
  *out = b.s;
  return tbld__ok(ctx);
}
