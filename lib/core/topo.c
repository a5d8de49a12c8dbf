/* Mesh topology: the edge table, face adjacency, ordered boundary loops and connected components. */
#include <stdlib.h>
#include <string.h>

#include "topo.h"

static int cmp_hekey(const void *x, const void *y) { /* by key, then half-edge: stable like the radix sort */
  const tbld__hekey *p = x, *q = y;
  if (p->key != q->key) return p->key < q->key ? -1 : 1;
  return p->he < q->he ? -1 : p->he > q->he;
}

int tbld__radix_sort(tbld__hekey *a, tbld__hekey *tmp, size_t n) {
  enum { BITS = 16, BUCKETS = 1 << BITS };
  if (n < 4096) { /* small sets: the buckets would cost more than the sort (the input comes in he order) */
    qsort(a, n, sizeof *a, cmp_hekey);
    return TBLD_OK;
  }
  size_t *count = malloc(BUCKETS * sizeof *count);
  if (!count) return TBLD_ENOMEM;
  tbld__hekey *src = a, *dst = tmp;
  for (int shift = 0; shift < 64; shift += BITS) {
    memset(count, 0, BUCKETS * sizeof *count);
    for (size_t i = 0; i < n; i++) count[(src[i].key >> shift) & (BUCKETS - 1)]++;
    if (n && count[(src[0].key >> shift) & (BUCKETS - 1)] == n) continue; /* all equal digit */
    size_t sum = 0;
    for (size_t b = 0; b < BUCKETS; b++) {
      size_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (size_t i = 0; i < n; i++) dst[count[(src[i].key >> shift) & (BUCKETS - 1)]++] = src[i];
    tbld__hekey *t = src;
    src = dst;
    dst = t;
  }
  if (src != a) memcpy(a, src, n * sizeof *a);
  free(count);
  return TBLD_OK;
}

int tbld__edges_build(const tbld_mesh *m, tbld__edges *e) {
  memset(e, 0, sizeof *e);
  size_t n = 3 * m->nt;
  e->he = tbld__malloc(n, sizeof *e->he);
  tbld__hekey *tmp = tbld__malloc(n, sizeof *tmp);
  if (!e->he || !tmp) {
    free(tmp);
    tbld__edges_free(e);
    return TBLD_ENOMEM;
  }
  size_t k = 0;
  for (size_t h = 0; h < n; h++) {
    uint64_t a = tbld__he_from(m, (uint32_t)h), b = tbld__he_to(m, (uint32_t)h);
    if (a == b) continue;
    e->he[k].key = a < b ? (a << 32) | b : (b << 32) | a;
    e->he[k].he = (uint32_t)h;
    k++;
  }
  e->nhe = k;
  int rc = tbld__radix_sort(e->he, tmp, k);
  free(tmp);
  if (rc != TBLD_OK) {
    tbld__edges_free(e);
    return rc;
  }
  size_t ne = 0;
  for (size_t i = 0; i < k; i++)
    if (i == 0 || e->he[i].key != e->he[i - 1].key) ne++;
  e->start = tbld__malloc(ne + 1, sizeof *e->start);
  if (!e->start) {
    tbld__edges_free(e);
    return TBLD_ENOMEM;
  }
  ne = 0;
  for (size_t i = 0; i < k; i++)
    if (i == 0 || e->he[i].key != e->he[i - 1].key) e->start[ne++] = i;
  e->start[ne] = k;
  e->nedges = ne;
  return TBLD_OK;
}

void tbld__edges_free(tbld__edges *e) {
  free(e->he);
  free(e->start);
  memset(e, 0, sizeof *e);
}

int tbld_mesh_face_adjacency(tbld_context *ctx, const tbld_mesh *m, int64_t *out, size_t n) {
  TBLD_CHECK_ARG(ctx, m && (out || m->nt == 0), "mesh or out is NULL");
  if (n < 3 * m->nt)
    return tbld__error(ctx, TBLD_EBUFS, "tbld_mesh_face_adjacency: need %zu entries, got %zu", 3 * m->nt, n);
  tbld__edges e;
  if (tbld__edges_build(m, &e) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_face_adjacency: out of memory");
  tbld__edges_adjacency(&e, m->nt, out);
  tbld__edges_free(&e);
  return tbld__ok(ctx);
}

void tbld__edges_adjacency(const tbld__edges *e, size_t nt, int64_t *out) {
  for (size_t i = 0; i < 3 * nt; i++) out[i] = TBLD_ADJ_BORDER; /* self-loop edges stay border */
  for (size_t k = 0; k < e->nedges; k++) {
    size_t s = e->start[k], c = e->start[k + 1] - s;
    if (c == 2) {
      uint32_t h0 = e->he[s].he, h1 = e->he[s + 1].he;
      out[h0] = h1 / 3;
      out[h1] = h0 / 3;
    } else if (c > 2) {
      for (size_t j = 0; j < c; j++) out[e->he[s + j].he] = TBLD_ADJ_NONMANIFOLD;
    }
  }
}

static uint32_t uf_find(uint32_t *p, uint32_t x) {
  while (p[x] != x) {
    p[x] = p[p[x]];
    x = p[x];
  }
  return x;
}

size_t tbld__face_components(const tbld_mesh *m, const tbld__edges *e, uint32_t *comp) {
  uint32_t *parent = tbld__malloc(m->nt, sizeof *parent);
  if (!parent) return SIZE_MAX;
  for (size_t f = 0; f < m->nt; f++) parent[f] = (uint32_t)f;
  for (size_t k = 0; k < e->nedges; k++)
    for (size_t j = e->start[k] + 1; j < e->start[k + 1]; j++) {
      uint32_t a = uf_find(parent, e->he[e->start[k]].he / 3), b = uf_find(parent, e->he[j].he / 3);
      if (a != b) parent[a < b ? b : a] = a < b ? a : b; /* root is the smallest face */
    }
  size_t nc = 0;
  for (size_t f = 0; f < m->nt; f++) {
    uint32_t r = uf_find(parent, (uint32_t)f);
    comp[f] = r == f ? (uint32_t)nc++ : comp[r];
  }
  free(parent);
  return nc;
}

int tbld_mesh_components(tbld_context *ctx, const tbld_mesh *m, tbld_lists **out) {
  TBLD_CHECK_ARG(ctx, m && out, "mesh or out is NULL");
  *out = NULL;
  tbld__edges e;
  if (tbld__edges_build(m, &e) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_components: out of memory");
  uint32_t *comp = tbld__malloc(m->nt, sizeof *comp);
  size_t nc = comp ? tbld__face_components(m, &e, comp) : SIZE_MAX;
  tbld__edges_free(&e);
  tbld_lists *l = nc != SIZE_MAX ? tbld__lists_alloc(nc, m->nt) : NULL;
  if (!l) {
    free(comp);
    return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_components: out of memory");
  }
  for (size_t f = 0; f < m->nt; f++) l->off[comp[f] + 1]++;
  for (size_t c = 0; c < nc; c++) l->off[c + 1] += l->off[c];
  size_t *fill = tbld__malloc(nc, sizeof *fill);
  if (!fill) {
    free(comp);
    tbld_lists_free(l);
    return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_components: out of memory");
  }
  if (nc) memcpy(fill, l->off, nc * sizeof *fill);
  for (size_t f = 0; f < m->nt; f++) l->items[fill[comp[f]]++] = (uint32_t)f;
  free(fill);
  free(comp);
  *out = l;
  return tbld__ok(ctx);
}

int tbld__boundary_loops(const tbld_mesh *m, const tbld__edges *e, tbld_lists **out) {
  *out = NULL;
  size_t nb = 0;
  for (size_t k = 0; k < e->nedges; k++) nb += e->start[k + 1] - e->start[k] == 1;
  /* outgoing boundary half-edges per vertex (CSR) */
  size_t *vstart = tbld__calloc(m->nv + 1, sizeof *vstart);
  uint32_t *bhe = tbld__malloc(nb, sizeof *bhe), *vout = tbld__malloc(nb, sizeof *vout);
  unsigned char *used = tbld__calloc(nb, 1);
  uint32_t *items = tbld__malloc(nb, sizeof *items);
  size_t *offs = tbld__malloc(nb + 1, sizeof *offs);
  int rc = TBLD_ENOMEM;
  if (!vstart || !bhe || !vout || !used || !items || !offs) goto done;
  nb = 0;
  for (size_t k = 0; k < e->nedges; k++)
    if (e->start[k + 1] - e->start[k] == 1) bhe[nb++] = e->he[e->start[k]].he;
  for (size_t i = 0; i < nb; i++) vstart[tbld__he_from(m, bhe[i]) + 1]++;
  for (size_t v = 0; v < m->nv; v++) vstart[v + 1] += vstart[v];
  {
    size_t *fill = tbld__malloc(m->nv + 1, sizeof *fill);
    if (!fill) goto done;
    memcpy(fill, vstart, (m->nv + 1) * sizeof *fill);
    for (size_t i = 0; i < nb; i++) vout[fill[tbld__he_from(m, bhe[i])]++] = (uint32_t)i;
    free(fill);
  }
  size_t nloops = 0, nitems = 0;
  offs[0] = 0;
  for (size_t i = 0; i < nb; i++) {
    if (used[i]) continue;
    size_t cur = i;
    for (;;) {
      used[cur] = 1;
      items[nitems++] = tbld__he_from(m, bhe[cur]);
      uint32_t v = tbld__he_to(m, bhe[cur]);
      size_t next = SIZE_MAX;
      for (size_t j = vstart[v]; j < vstart[v + 1]; j++)
        if (!used[vout[j]]) {
          next = vout[j];
          break;
        }
      if (next == SIZE_MAX) break;
      cur = next;
    }
    offs[++nloops] = nitems;
  }
  tbld_lists *l = tbld__lists_alloc(nloops, nitems);
  if (!l) goto done;
  memcpy(l->off, offs, (nloops + 1) * sizeof *offs);
  if (nitems) memcpy(l->items, items, nitems * sizeof *items);
  *out = l;
  rc = TBLD_OK;
done:
  free(vstart);
  free(bhe);
  free(vout);
  free(used);
  free(items);
  free(offs);
  return rc;
}

int tbld_mesh_boundary_loops(tbld_context *ctx, const tbld_mesh *m, tbld_lists **out) {
  TBLD_CHECK_ARG(ctx, m && out, "mesh or out is NULL");
  *out = NULL;
  tbld__edges e;
  if (tbld__edges_build(m, &e) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_boundary_loops: out of memory");
  int rc = tbld__boundary_loops(m, &e, out);
  tbld__edges_free(&e);
  if (rc != TBLD_OK) return tbld__error(ctx, rc, "tbld_mesh_boundary_loops: out of memory");
  return tbld__ok(ctx);
}
