/* The mesh container: creation from arrays, views, append/weld, translate, and per-face/vertex measures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "geom.h"

const char *tbld_label_name(int label) {
  switch (label) {
    case TBLD_LABEL_TERRAIN: return "terrain";
    case TBLD_LABEL_WALL: return "wall";
    case TBLD_LABEL_ROOF: return "roof";
    case TBLD_LABEL_BASE: return "base";
    default: return "unknown";
  }
}

static const char *const material_names[TBLD_MATERIAL_COUNT] = {
    "none",     "concrete", "brick",      "plasterboard", "wood",  "glass",           "ceiling_board",    "chipboard",
    "plywood",  "marble",   "floorboard", "metal",        "very_dry_ground", "medium_dry_ground", "wet_ground"};

const char *tbld_material_name(int material) {
  return material >= 0 && material < TBLD_MATERIAL_COUNT ? material_names[material] : NULL;
}

int tbld_material_from_name(const char *name) {
  for (int k = 1; name && k < TBLD_MATERIAL_COUNT; k++)
    if (!strcmp(name, material_names[k])) return k;
  return -1;
}

/* Display colours (linear RGB in 0..1) of the materials, for the writers' colours and the preview. */
static const float material_rgb[TBLD_MATERIAL_COUNT][3] = {
    {0.50f, 0.50f, 0.50f}, {0.62f, 0.62f, 0.60f}, {0.70f, 0.33f, 0.24f}, {0.90f, 0.88f, 0.84f}, {0.55f, 0.38f, 0.22f},
    {0.55f, 0.78f, 0.90f}, {0.85f, 0.84f, 0.78f}, {0.75f, 0.62f, 0.42f}, {0.80f, 0.66f, 0.45f}, {0.93f, 0.91f, 0.86f},
    {0.60f, 0.45f, 0.30f}, {0.42f, 0.47f, 0.56f}, {0.80f, 0.70f, 0.50f}, {0.52f, 0.60f, 0.34f}, {0.33f, 0.40f, 0.30f}};

void tbld__material_rgb(int material, float rgb[3]) {
  const float *c = material_rgb[material >= 0 && material < TBLD_MATERIAL_COUNT ? material : 0];
  rgb[0] = c[0], rgb[1] = c[1], rgb[2] = c[2];
}

const char *tbld__material_names(char *buf, size_t n) {
  size_t k = 0;
  buf[0] = 0;
  for (int m = 1; m < TBLD_MATERIAL_COUNT && k < n; m++)
    k += (size_t)snprintf(buf + k, n - k, "%s%s", m > 1 ? ", " : "", material_names[m]);
  return buf;
}

int tbld_material_of_label(int label) {
  switch (label) {
    case TBLD_LABEL_TERRAIN: return TBLD_MATERIAL_MEDIUM_DRY_GROUND;
    case TBLD_LABEL_ROOF: return TBLD_MATERIAL_METAL;
    default: return TBLD_MATERIAL_CONCRETE;
  }
}

void tbld__faces_copy(tbld_mesh *dst, size_t d, const tbld_mesh *src, size_t s, size_t n) {
  if (!n) return;
  memcpy(dst->label + d, src->label + s, n);
  memcpy(dst->object + d, src->object + s, n * sizeof(int32_t));
  memcpy(dst->material + d, src->material + s, n);
}

int tbld__mesh_outward_labelled(tbld_mesh *m) {
  double vol = 0;
  for (size_t f = 0; f < m->nt; f++) {
    const double *p = tbld__vtx(m, f, 0), *q = tbld__vtx(m, f, 1), *r = tbld__vtx(m, f, 2);
    vol += p[0] * (q[1] * r[2] - q[2] * r[1]) - p[1] * (q[0] * r[2] - q[2] * r[0]) + p[2] * (q[0] * r[1] - q[1] * r[0]);
  }
  for (size_t f = 0; f < m->nt; f++) {
    uint32_t *t = m->tri + 3 * f;
    if (vol < 0) { /* inward: reverse every face */
      uint32_t x = t[1];
      t[1] = t[2], t[2] = x;
    }
    if (m->label[f] != TBLD_LABEL_UNKNOWN) continue;
    double n[3];
    tbld__tri_cross(m, f, n);
    double l = tbld__norm(n);
    m->label[f] = l > 0 && n[2] > 0.5 * l ? TBLD_LABEL_ROOF : l > 0 && n[2] < -0.5 * l ? TBLD_LABEL_BASE : TBLD_LABEL_WALL;
  }
  return vol < 0;
}

tbld_mesh *tbld__mesh_alloc(size_t nv, size_t nt) {
  tbld_mesh *m = calloc(1, sizeof *m);
  if (!m) return NULL;
  m->nv = nv;
  m->nt = nt;
  m->xyz = tbld__malloc(nv, 3 * sizeof(double));
  m->tri = tbld__malloc(nt, 3 * sizeof(uint32_t));
  m->label = tbld__calloc(nt, sizeof(uint8_t));
  m->object = tbld__malloc(nt, sizeof(int32_t));
  m->material = tbld__calloc(nt, sizeof(uint8_t));
  if (!m->xyz || !m->tri || !m->label || !m->object || !m->material || nv > SIZE_MAX / 3 || nt > SIZE_MAX / 3) {
    tbld_mesh_free(m);
    return NULL;
  }
  for (size_t i = 0; i < nt; i++) m->object[i] = -1;
  return m;
}

void tbld_mesh_free(tbld_mesh *m) {
  if (!m) return;
  free(m->xyz);
  free(m->tri);
  free(m->label);
  free(m->object);
  free(m->material);
  free(m->verdict);
  free(m);
}

void tbld__mesh_changed(tbld_mesh *m) {
  free(m->verdict);
  m->verdict = NULL;
}

int tbld_mesh_new(tbld_context *ctx, const double *xyz, size_t nverts, const uint32_t *tris, size_t ntris,
                  const uint8_t *labels, const int32_t *objects, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, xyz || nverts == 0, "xyz is NULL but nverts > 0");
  TBLD_CHECK_ARG(ctx, tris || ntris == 0, "tris is NULL but ntris > 0");
  if (nverts > UINT32_MAX)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_new: %zu vertices exceed the 32-bit index range", nverts);
  for (size_t i = 0; i < 3 * nverts; i++)
    if (!isfinite(xyz[i]) || fabs(xyz[i]) > TBLD__MAX_COORD)
      return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_new: vertex %zu has a%s coordinate (%g)", i / 3,
                         isfinite(xyz[i]) ? "n absurd (beyond 1e9 m)" : " non-finite", xyz[i]);
  for (size_t i = 0; i < 3 * ntris; i++)
    if (tris[i] >= nverts)
      return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_new: triangle %zu uses vertex %u but there are %zu vertices",
                         i / 3, tris[i], nverts);
  tbld_mesh *m = tbld__mesh_alloc(nverts, ntris);
  if (!m) return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_new: out of memory for %zu vertices, %zu triangles",
                             nverts, ntris);
  if (nverts) memcpy(m->xyz, xyz, 3 * nverts * sizeof(double));
  if (ntris) memcpy(m->tri, tris, 3 * ntris * sizeof(uint32_t));
  if (labels && ntris) memcpy(m->label, labels, ntris);
  if (objects && ntris) memcpy(m->object, objects, ntris * sizeof(int32_t));
  *out = m;
  return tbld__ok(ctx);
}

size_t tbld_mesh_num_vertices(tbld_context *ctx, const tbld_mesh *m) { (void)ctx; return m ? m->nv : 0; }
size_t tbld_mesh_num_triangles(tbld_context *ctx, const tbld_mesh *m) { (void)ctx; return m ? m->nt : 0; }
const double *tbld_mesh_vertices(tbld_context *ctx, const tbld_mesh *m) {
  (void)ctx;
  return m && m->nv ? m->xyz : NULL;
}
const uint32_t *tbld_mesh_triangles(tbld_context *ctx, const tbld_mesh *m) {
  (void)ctx;
  return m && m->nt ? m->tri : NULL;
}
const uint8_t *tbld_mesh_labels(tbld_context *ctx, const tbld_mesh *m) {
  (void)ctx;
  return m && m->nt ? m->label : NULL;
}
const int32_t *tbld_mesh_objects(tbld_context *ctx, const tbld_mesh *m) {
  (void)ctx;
  return m && m->nt ? m->object : NULL;
}
const uint8_t *tbld_mesh_materials(tbld_context *ctx, const tbld_mesh *m) {
  (void)ctx;
  return m && m->nt ? m->material : NULL;
}

int tbld_mesh_with_materials(tbld_context *ctx, const tbld_mesh *mesh, const uint8_t *materials, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  for (size_t f = 0; materials && f < mesh->nt; f++)
    if (materials[f] >= TBLD_MATERIAL_COUNT)
      return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_with_materials: face %zu has material %u; materials are 0 to %d",
                         f, (unsigned)materials[f], TBLD_MATERIAL_COUNT - 1);
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_append(ctx, mesh, NULL, 0, &m);
  if (rc != TBLD_OK) return rc;
  if (mesh->nt) {
    if (materials) memcpy(m->material, materials, mesh->nt);
    else memset(m->material, 0, mesh->nt);
  }
  *out = m;
  return tbld__ok(ctx);
}

int tbld_mesh_with_objects(tbld_context *ctx, const tbld_mesh *mesh, const int32_t *objects, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  for (size_t f = 0; objects && f < mesh->nt; f++)
    if (objects[f] < -1)
      return tbld__error(ctx, TBLD_EINVAL, "face %zu has object id %d; ids are -1 (none) or more", f, (int)objects[f]);
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_append(ctx, mesh, NULL, 0, &m);
  if (rc != TBLD_OK) return rc;
  for (size_t f = 0; f < mesh->nt; f++) m->object[f] = objects ? objects[f] : -1;
  *out = m;
  return tbld__ok(ctx);
}

/* Vertex remap that merges exactly equal coordinates: sort indices by (x, y, z), keep the first. */
typedef struct { const double *p; uint32_t i; } vkey;
static int vkey_cmp(const void *a, const void *b) {
  const vkey *u = a, *v = b;
  for (int k = 0; k < 3; k++) {
    if (u->p[k] < v->p[k]) return -1;
    if (u->p[k] > v->p[k]) return 1;
  }
  return u->i < v->i ? -1 : u->i > v->i;
}

int tbld__weld_map(const double *xyz, size_t nv, uint32_t *map, size_t *out_kept) {
  vkey *keys = tbld__malloc(nv, sizeof *keys);
  if (!keys) return TBLD_ENOMEM;
  for (size_t i = 0; i < nv; i++) {
    keys[i].p = xyz + 3 * i;
    keys[i].i = (uint32_t)i;
  }
  qsort(keys, nv, sizeof *keys, vkey_cmp);
  for (size_t i = 0; i < nv; i++) map[i] = (uint32_t)i;
  for (size_t i = 1; i < nv; i++) {
    const double *a = keys[i - 1].p, *b = keys[i].p;
    if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) map[keys[i].i] = map[keys[i - 1].i];
  }
  free(keys);
  /* compact: representative indices become 0..kept-1 in order of first occurrence */
  size_t kept = 0;
  uint32_t *newidx = tbld__malloc(nv, sizeof *newidx);
  if (!newidx) return TBLD_ENOMEM;
  for (size_t i = 0; i < nv; i++) {
    if (map[i] == i) newidx[i] = (uint32_t)kept++;
    map[i] = newidx[map[i]];
  }
  free(newidx);
  *out_kept = kept;
  return TBLD_OK;
}

int tbld__mesh_weld(const tbld_mesh *in, tbld_mesh **out) {
  *out = NULL;
  uint32_t *map = tbld__malloc(in->nv, sizeof *map);
  if (!map) return TBLD_ENOMEM;
  size_t kept = 0;
  if (tbld__weld_map(in->xyz, in->nv, map, &kept) != TBLD_OK) {
    free(map);
    return TBLD_ENOMEM;
  }
  tbld_mesh *m = tbld__mesh_alloc(kept, in->nt);
  if (!m) {
    free(map);
    return TBLD_ENOMEM;
  }
  for (size_t i = 0; i < in->nv; i++) memcpy(m->xyz + 3 * map[i], in->xyz + 3 * i, 3 * sizeof(double));
  for (size_t i = 0; i < 3 * in->nt; i++) m->tri[i] = map[in->tri[i]];
  tbld__faces_copy(m, 0, in, 0, in->nt);
  free(map);
  *out = m;
  return TBLD_OK;
}

int tbld_mesh_append(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, unsigned int flags,
                     tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, a, "mesh a is NULL");
  TBLD_CHECK_ARG(ctx, (flags & ~(unsigned)TBLD_APPEND_WELD) == 0, "unknown flags");
  size_t bnv = b ? b->nv : 0, bnt = b ? b->nt : 0;
  if (a->nv + bnv > UINT32_MAX)
    return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_append: %zu vertices exceed the 32-bit index range",
                       a->nv + bnv);
  tbld_mesh *m = tbld__mesh_alloc(a->nv + bnv, a->nt + bnt);
  if (!m) return tbld__error(ctx, TBLD_ENOMEM, "tbld_mesh_append: out of memory");
  if (a->nv) memcpy(m->xyz, a->xyz, 3 * a->nv * sizeof(double));
  if (bnv) memcpy(m->xyz + 3 * a->nv, b->xyz, 3 * bnv * sizeof(double));
  if (a->nt) memcpy(m->tri, a->tri, 3 * a->nt * sizeof(uint32_t));
  tbld__faces_copy(m, 0, a, 0, a->nt);
  for (size_t i = 0; i < 3 * bnt; i++) m->tri[3 * a->nt + i] = b->tri[i] + (uint32_t)a->nv;
  if (bnt) tbld__faces_copy(m, a->nt, b, 0, bnt);
  if (flags & TBLD_APPEND_WELD) {
    tbld_mesh *w = NULL;
    int rc = tbld__mesh_weld(m, &w);
    tbld_mesh_free(m);
    if (rc != TBLD_OK) return tbld__error(ctx, rc, "tbld_mesh_append: out of memory while welding");
    m = w;
  }
  *out = m;
  return tbld__ok(ctx);
}

int tbld_mesh_translate(tbld_context *ctx, const tbld_mesh *mesh, double dx, double dy, double dz,
                        tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, out, "out is NULL");
  *out = NULL;
  TBLD_CHECK_ARG(ctx, mesh, "mesh is NULL");
  TBLD_CHECK_ARG(ctx, isfinite(dx) && isfinite(dy) && isfinite(dz), "offset is not finite");
  int rc = tbld_mesh_append(ctx, mesh, NULL, 0, out);
  if (rc != TBLD_OK) return rc;
  tbld__mesh_changed(*out);
  for (size_t i = 0; i < mesh->nv; i++) {
    (*out)->xyz[3 * i] += dx;
    (*out)->xyz[3 * i + 1] += dy;
    (*out)->xyz[3 * i + 2] += dz;
  }
  return tbld__ok(ctx);
}

int tbld_mesh_bbox(tbld_context *ctx, const tbld_mesh *mesh, double out[6]) {
  TBLD_CHECK_ARG(ctx, mesh && out, "mesh or out is NULL");
  if (mesh->nv == 0) return tbld__error(ctx, TBLD_EINVAL, "tbld_mesh_bbox: the mesh has no vertices");
  tbld__bbox(mesh->xyz, mesh->nv, out);
  return tbld__ok(ctx);
}

int tbld_mesh_area(tbld_context *ctx, const tbld_mesh *mesh, double *out) {
  TBLD_CHECK_ARG(ctx, mesh && out, "mesh or out is NULL");
  double s = 0;
  for (size_t f = 0; f < mesh->nt; f++) s += tbld__tri_area(mesh, f);
  *out = s;
  return tbld__ok(ctx);
}

int tbld_mesh_face_areas(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n) {
  TBLD_CHECK_ARG(ctx, mesh && (out || mesh->nt == 0), "mesh or out is NULL");
  if (n < mesh->nt) return tbld__error(ctx, TBLD_EBUFS, "tbld_mesh_face_areas: need %zu entries, got %zu", mesh->nt, n);
  for (size_t f = 0; f < mesh->nt; f++) out[f] = tbld__tri_area(mesh, f);
  return tbld__ok(ctx);
}

int tbld_mesh_face_normals(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n) {
  TBLD_CHECK_ARG(ctx, mesh && (out || mesh->nt == 0), "mesh or out is NULL");
  if (n < 3 * mesh->nt)
    return tbld__error(ctx, TBLD_EBUFS, "tbld_mesh_face_normals: need %zu entries, got %zu", 3 * mesh->nt, n);
  for (size_t f = 0; f < mesh->nt; f++) tbld__tri_normal(mesh, f, out + 3 * f);
  return tbld__ok(ctx);
}

int tbld_mesh_vertex_normals(tbld_context *ctx, const tbld_mesh *mesh, double *out, size_t n) {
  TBLD_CHECK_ARG(ctx, mesh && (out || mesh->nv == 0), "mesh or out is NULL");
  if (n < 3 * mesh->nv)
    return tbld__error(ctx, TBLD_EBUFS, "tbld_mesh_vertex_normals: need %zu entries, got %zu", 3 * mesh->nv, n);
  memset(out, 0, 3 * mesh->nv * sizeof(double));
  for (size_t f = 0; f < mesh->nt; f++) {
    double nrm[3], ang[3];
    tbld__tri_normal(mesh, f, nrm);
    tbld__tri_angles(mesh, f, ang);
    for (int k = 0; k < 3; k++) {
      double *o = out + 3 * mesh->tri[3 * f + k];
      for (int c = 0; c < 3; c++) o[c] += ang[k] * nrm[c];
    }
  }
  for (size_t v = 0; v < mesh->nv; v++) tbld__normalize(out + 3 * v);
  return tbld__ok(ctx);
}

tbld_lists *tbld__lists_alloc(size_t count, size_t total) {
  tbld_lists *l = calloc(1, sizeof *l);
  if (!l) return NULL;
  l->count = count;
  l->off = tbld__calloc(count + 1, sizeof(size_t));
  l->items = tbld__malloc(total, sizeof(uint32_t));
  if (!l->off || !l->items) {
    tbld_lists_free(l);
    return NULL;
  }
  return l;
}

void tbld_lists_free(tbld_lists *l) {
  if (!l) return;
  free(l->off);
  free(l->items);
  free(l);
}

size_t tbld_lists_count(tbld_context *ctx, const tbld_lists *l) { (void)ctx; return l ? l->count : 0; }
size_t tbld_lists_size(tbld_context *ctx, const tbld_lists *l, size_t i) {
  (void)ctx;
  return l && i < l->count ? l->off[i + 1] - l->off[i] : 0;
}
const uint32_t *tbld_lists_items(tbld_context *ctx, const tbld_lists *l, size_t i) {
  (void)ctx;
  return l && i < l->count ? l->items + l->off[i] : NULL;
}

static int cmp_u32(const void *a, const void *b) {
  uint32_t x = *(const uint32_t *)a, y = *(const uint32_t *)b;
  return x < y ? -1 : x > y;
}

tbld_mesh *tbld__mesh_subset(const tbld_mesh *m, const size_t *faces, size_t n, uint32_t **vmap) {
  uint32_t *v = tbld__malloc(3 * n + 1, sizeof(uint32_t));
  if (!v) return NULL;
  size_t nv = 0;
  /* a large part: a dense map over the mesh's vertices; a small one: sorted ids and binary search */
  uint32_t *dense = 8 * n >= m->nv ? tbld__malloc(m->nv + 1, sizeof(uint32_t)) : NULL;
  if (dense) {
    memset(dense, 0, (m->nv + 1) * sizeof(uint32_t));
    for (size_t i = 0; i < 3 * n; i++) dense[m->tri[3 * faces[i / 3] + i % 3]] = 1;
    for (size_t w = 0; w < m->nv; w++)
      if (dense[w]) dense[w] = (uint32_t)nv, v[nv++] = (uint32_t)w;
  } else {
    for (size_t i = 0; i < n; i++) memcpy(v + 3 * i, m->tri + 3 * faces[i], 3 * sizeof(uint32_t));
    qsort(v, 3 * n, sizeof *v, cmp_u32);
    for (size_t i = 0; i < 3 * n; i++)
      if (!nv || v[i] != v[nv - 1]) v[nv++] = v[i];
  }
  tbld_mesh *sub = tbld__mesh_alloc(nv, n);
  if (!sub) {
    free(v), free(dense);
    return NULL;
  }
  for (size_t i = 0; i < nv; i++) memcpy(sub->xyz + 3 * i, m->xyz + 3 * (size_t)v[i], 3 * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    for (int k = 0; k < 3; k++) {
      uint32_t g = m->tri[3 * faces[i] + k];
      sub->tri[3 * i + k] = dense ? dense[g] : (uint32_t)((uint32_t *)bsearch(&g, v, nv, sizeof *v, cmp_u32) - v);
    }
    tbld__face_copy(sub, i, m, faces[i]);
  }
  free(dense);
  if (vmap) *vmap = v;
  else free(v);
  return sub;
}
