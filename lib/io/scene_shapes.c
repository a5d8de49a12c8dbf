/* Scenes for ray tracers: a mesh's faces grouped into shapes (by material, or by object and material), each a
 * mesh of its own, and the local origin that the scene's float32 coordinates are written from. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/geom.h"
#include "scene_internal.h"
#include "../core/versioned.h"

typedef struct {
  int64_t key; /* object (or 0) * 256 + material */
  size_t face;
} keyed;

static int by_key(const void *a, const void *b) {
  const keyed *u = a, *v = b;
  if (u->key != v->key) return u->key < v->key ? -1 : 1;
  return u->face < v->face ? -1 : u->face > v->face;
}

void tbld__scene_origin(const tbld_mesh *m, const tbld_scene_options *o, double origin[3]) {
  if (o->use_origin) {
    memcpy(origin, o->origin, 3 * sizeof(double));
    return;
  }
  double b[6] = {0, 0, 0, 0, 0, 0};
  if (m->nv) tbld__bbox(m->xyz, m->nv, b);
  origin[0] = round(0.5 * (b[0] + b[3])), origin[1] = round(0.5 * (b[1] + b[4])), origin[2] = 0;
}

static int check_options(tbld_context *ctx, const tbld_scene_options *o, const char *path) {
  if (o->group != TBLD_GROUP_MATERIAL && o->group != TBLD_GROUP_OBJECT)
    return tbld__error(ctx, TBLD_EINVAL, "%s: group %d is neither TBLD_GROUP_MATERIAL nor TBLD_GROUP_OBJECT", path,
                       o->group);
  if (!(o->thickness > 0 && isfinite(o->thickness)))
    return tbld__error(ctx, TBLD_EINVAL, "%s: the materials' thickness %g is not a positive length", path, o->thickness);
  if (o->use_origin && !(isfinite(o->origin[0]) && isfinite(o->origin[1]) && isfinite(o->origin[2])))
    return tbld__error(ctx, TBLD_EINVAL, "%s: the local origin is not finite", path);
  return TBLD_OK;
}

int tbld__scene_take(tbld_context *ctx, const tbld_scene_options *opts, const tbld_mesh *m, const char *path,
                     tbld_scene_options *o) {
  if (tbld__take_scene_options(ctx, opts, o) != TBLD_OK) return TBLD_EINVAL;
  int rc = check_options(ctx, o, path);
  if (rc == TBLD_OK && !m->nt) rc = tbld__error(ctx, TBLD_EINVAL, "%s: the mesh has no face to write", path);
  return rc;
}

void tbld__scene_precision_warning(tbld_context *ctx, const tbld_mesh *m, const double origin[3], const char *path) {
  double b[6], big = 0;
  tbld_mesh_bbox(ctx, m, b);
  for (int k = 0; k < 6; k++) big = fmax(big, fabs(b[k] - origin[k % 3]));
  if (big > 8192)
    tbld__log(ctx, TBLD_LOG_WARNING, "%s: coordinates up to %.0f m from the origin keep %.1f mm in float32", path, big,
              1000 * big * 0x1p-24);
}

/* Shape s: the faces faces[0..n) of m, all of one key. */
static int shape_of(const tbld_mesh *m, const keyed *faces, size_t n, int by_object, tbld__shape *s) {
  size_t *f = malloc(n * sizeof *f);
  if (!f) return TBLD_ENOMEM;
  for (size_t i = 0; i < n; i++) f[i] = faces[i].face;
  s->material = (uint8_t)tbld__face_material(m, f[0]);
  s->object = by_object ? m->object[f[0]] : -1;
  s->by_object = by_object;
  s->mesh = tbld__mesh_subset(m, f, n, NULL);
  free(f);
  if (!s->mesh) return TBLD_ENOMEM;
  const char *mat = tbld_material_name(s->material);
  if (!by_object) snprintf(s->id, sizeof s->id, "mesh-%s", mat);
  else if (s->object < 0) snprintf(s->id, sizeof s->id, "mesh-terrain-%s", mat);
  else snprintf(s->id, sizeof s->id, "mesh-%ld-%s", (long)s->object, mat);
  return TBLD_OK;
}

int tbld__scene_shapes(tbld_context *ctx, const tbld_mesh *m, const tbld_scene_options *o, tbld__shapes *out) {
  memset(out, 0, sizeof *out);
  tbld__scene_origin(m, o, out->origin);
  keyed *k = malloc((m->nt ? m->nt : 1) * sizeof *k);
  if (!k) return tbld__error(ctx, TBLD_ENOMEM, "scene: out of memory for %zu faces", m->nt);
  int by_object = o->group == TBLD_GROUP_OBJECT;
  for (size_t f = 0; f < m->nt; f++) {
    int64_t obj = by_object ? (int64_t)m->object[f] : 0;
    k[f].key = obj * 256 + tbld__face_material(m, f), k[f].face = f;
  }
  qsort(k, m->nt, sizeof *k, by_key);
  size_t ns = 0;
  for (size_t f = 0; f < m->nt; f++) ns += !f || k[f].key != k[f - 1].key;
  out->s = calloc(ns ? ns : 1, sizeof *out->s);
  int rc = out->s ? TBLD_OK : TBLD_ENOMEM;
  for (size_t f = 0, e; rc == TBLD_OK && f < m->nt; f = e) {
    for (e = f + 1; e < m->nt && k[e].key == k[f].key;) e++;
    rc = shape_of(m, k + f, e - f, by_object, out->s + out->n);
    if (rc == TBLD_OK) out->n++;
  }
  free(k);
  if (rc != TBLD_OK) {
    tbld__scene_shapes_free(out);
    return tbld__error(ctx, rc, "scene: out of memory for the shapes");
  }
  return TBLD_OK;
}

void tbld__scene_shapes_free(tbld__shapes *s) {
  for (size_t i = 0; s->s && i < s->n; i++) tbld_mesh_free(s->s[i].mesh);
  free(s->s);
  memset(s, 0, sizeof *s);
}
