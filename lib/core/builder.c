/* Growable arrays and the labelled-mesh builder that readers and solids fill. */
#include "builder.h"

#include <stdlib.h>
#include <string.h>

int tbld__grow_slow(void **p, size_t *cap, size_t need, size_t elem) {
  size_t c = *cap ? *cap : 16;
  while (c < need) c *= 2;
  void *q = realloc(*p, c * elem);
  if (!q) return 0;
  *p = q, *cap = c;
  return 1;
}

int tbld__grow_arrays_slow(size_t *cap, size_t need, void **const p[], const size_t elem[], size_t n) {
  size_t c = *cap ? *cap : 16;
  while (c < need) c *= 2;
  for (size_t i = 0; i < n; i++) {
    void *q = realloc(*p[i], c * elem[i]);
    if (!q) return 0;
    *p[i] = q;
  }
  *cap = c;
  return 1;
}

int tbld__lmesh_reserve(tbld__lmesh *b, size_t nv, size_t nt) {
  size_t cx = 3 * b->capv; /* in doubles; a vertex is three */
  if (!tbld__grow((void **)&b->xyz, &cx, 3 * (b->nv + nv), sizeof(double))) return 0;
  b->capv = cx / 3;
  void **const faces[] = {(void **)&b->tri, (void **)&b->label, (void **)&b->object, (void **)&b->materials};
  const size_t elem[] = {3 * sizeof *b->tri, sizeof *b->label, sizeof *b->object, sizeof *b->materials};
  if (!tbld__grow_arrays(&b->capt, b->nt + nt, faces, elem, 4)) return 0;
  return 1;
}

int tbld__lmesh_vertex(tbld__lmesh *b, double x, double y, double z) {
  if (!tbld__lmesh_reserve(b, 1, 0)) return TBLD_ENOMEM;
  double *p = b->xyz + 3 * b->nv++;
  p[0] = x, p[1] = y, p[2] = z;
  return TBLD_OK;
}

void tbld__lmesh_face(tbld__lmesh *b, uint32_t u, uint32_t v, uint32_t w, uint8_t label, int32_t object) {
  uint32_t *t = b->tri + 3 * b->nt;
  t[0] = u, t[1] = v, t[2] = w;
  b->label[b->nt] = label;
  b->materials[b->nt] = b->material;
  b->object[b->nt++] = object;
}

int tbld__lmesh_polygon(tbld__lmesh *b, const uint32_t *idx, size_t n, uint8_t label, int32_t object) {
  if (n >= 3 && !tbld__lmesh_reserve(b, 0, n - 2)) return TBLD_ENOMEM;
  for (size_t i = 1; i + 1 < n; i++) tbld__lmesh_face(b, idx[0], idx[i], idx[i + 1], label, object);
  return TBLD_OK;
}

tbld_mesh *tbld__lmesh_mesh(const tbld__lmesh *b) {
  tbld_mesh *m = tbld__mesh_alloc(b->nv, b->nt);
  if (!m) return NULL;
  if (b->nv) memcpy(m->xyz, b->xyz, 3 * b->nv * sizeof(double));
  if (b->nt) {
    memcpy(m->tri, b->tri, 3 * b->nt * sizeof(uint32_t));
    memcpy(m->label, b->label, b->nt);
    memcpy(m->object, b->object, b->nt * sizeof(int32_t));
    memcpy(m->material, b->materials, b->nt);
  }
  return m;
}

void tbld__lmesh_free(tbld__lmesh *b) {
  free(b->xyz), free(b->tri), free(b->label), free(b->object), free(b->materials);
  memset(b, 0, sizeof *b);
}
