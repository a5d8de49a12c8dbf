/* The glTF 2.0 binary writer (.glb): one mesh primitive per shape (per material, or per object and material),
 * a PBR colour per material, float32 positions less the local origin, z up turned to glTF's y up. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "locale_c.h"
#include "scene_internal.h"

/* The binary chunk, growing. */
typedef struct {
  unsigned char *b;
  size_t n, cap;
} bin;

static int bin_put(bin *B, const void *p, size_t n) {
  if (!tbld__grow((void **)&B->b, &B->cap, B->n + n, 1)) return 0;
  memcpy(B->b + B->n, p, n), B->n += n;
  return 1;
}

/* Shape s's positions (glTF axes: x east, y up, z south) and indices into B; their float bounds into lo, hi. */
static int shape_data(bin *B, const tbld__shape *s, const double origin[3], float lo[3], float hi[3]) {
  const tbld_mesh *m = s->mesh;
  for (int k = 0; k < 3; k++) lo[k] = INFINITY, hi[k] = -INFINITY;
  for (size_t v = 0; v < m->nv; v++) {
    const double *p = m->xyz + 3 * v;
    float g[3] = {(float)(p[0] - origin[0]), (float)(p[2] - origin[2]), (float)-(p[1] - origin[1])};
    unsigned char b[12];
    for (int k = 0; k < 3; k++) {
      tbld__put_f32(b + 4 * k, g[k]);
      lo[k] = fminf(lo[k], g[k]), hi[k] = fmaxf(hi[k], g[k]);
    }
    if (!bin_put(B, b, 12)) return 0;
  }
  for (size_t t = 0; t < 3 * m->nt; t++) {
    unsigned char b[4];
    tbld__put_u32(b, m->tri[t]);
    if (!bin_put(B, b, 4)) return 0;
  }
  return 1;
}

static void json_floats(tbld__strbuf *J, const float *v, int n) {
  char s[40];
  tbld__sb_printf(J, "[");
  for (int k = 0; k < n; k++) tbld__sb_printf(J, "%s%s", k ? "," : "", tbld__fmt_double(s, sizeof s, (double)v[k]));
  tbld__sb_printf(J, "]");
}

/* The materials used, in the order of their codes, each with its colour; index[] maps a material to its glTF
 * index (-1: unused). */
static void json_materials(tbld__strbuf *J, const tbld__shapes *S, const tbld_scene_options *o, int index[]) {
  int n = 0;
  char th[40];
  for (int k = 0; k < TBLD_MATERIAL_COUNT; k++) index[k] = -1;
  for (size_t i = 0; i < S->n; i++) index[S->s[i].material] = 0;
  tbld__sb_printf(J, "\"materials\":[");
  for (int k = 0; k < TBLD_MATERIAL_COUNT; k++) {
    if (index[k] < 0) continue;
    float c[4] = {0, 0, 0, 1};
    tbld__material_rgb(k, c);
    tbld__sb_printf(J, "%s{\"name\":\"%s\",\"pbrMetallicRoughness\":{\"baseColorFactor\":", n ? "," : "",
                    tbld_material_name(k));
    json_floats(J, c, 4);
    tbld__sb_printf(J, ",\"metallicFactor\":%s,\"roughnessFactor\":0.8},\"extras\":{\"itu_material\":\"%s\","
                    "\"thickness\":%s}}", k == TBLD_MATERIAL_METAL ? "0.8" : "0", tbld_material_name(k),
                    tbld__fmt_double(th, sizeof th, o->thickness));
    index[k] = n++;
  }
  tbld__sb_printf(J, "],");
}

static void json_asset(tbld__strbuf *J, const tbld__shapes *S, const tbld_scene_options *o) {
  tbld__sb_printf(J, "{\"asset\":{\"version\":\"2.0\",\"generator\":\"libterrabld %s\",\"extras\":{\"tbld_origin\":[",
                  TBLD_VERSION_STRING);
  for (int k = 0; k < 3; k++) tbld__sb_printf(J, k ? "," : ""), tbld__sb_json_double(J, S->origin[k]);
  tbld__sb_printf(J, "],\"crs\":");
  if (o->crs) tbld__sb_json_string(J, o->crs);
  else tbld__sb_printf(J, "null");
  tbld__sb_printf(J, ",\"axes\":\"glTF x = x - origin x, y = z - origin z (up), z = origin y - y\"}},");
}

/* Meshes: one per object (one in all when grouped by material), a primitive per shape; then the nodes. */
static void json_meshes(tbld__strbuf *J, const tbld__shapes *S, const int mat_index[]) {
  size_t nmesh = 0;
  tbld__sb_printf(J, "\"meshes\":[");
  for (size_t i = 0; i < S->n; i++) {
    int first = !i || S->s[i].object != S->s[i - 1].object;
    if (first && i) tbld__sb_printf(J, "]},");
    if (first) {
      if (!S->s[i].by_object) tbld__sb_printf(J, "{\"name\":\"scene\",\"primitives\":[");
      else if (S->s[i].object < 0) tbld__sb_printf(J, "{\"name\":\"terrain\",\"primitives\":[");
      else tbld__sb_printf(J, "{\"name\":\"object_%ld\",\"primitives\":[", (long)S->s[i].object);
      nmesh++;
    }
    tbld__sb_printf(J, "%s{\"attributes\":{\"POSITION\":%zu},\"indices\":%zu,\"material\":%d,\"mode\":4}",
                    first ? "" : ",", 2 * i, 2 * i + 1, mat_index[S->s[i].material]);
  }
  tbld__sb_printf(J, "]}],\"nodes\":[");
  for (size_t k = 0; k < nmesh; k++) tbld__sb_printf(J, "%s{\"mesh\":%zu}", k ? "," : "", k);
  tbld__sb_printf(J, "],\"scene\":0,\"scenes\":[{\"nodes\":[");
  for (size_t k = 0; k < nmesh; k++) tbld__sb_printf(J, "%s%zu", k ? "," : "", k);
  tbld__sb_printf(J, "]}],");
}

/* The binary chunk and the accessors and buffer views over it (positions, then indices, per shape). */
static int json_buffers(tbld__strbuf *J, const tbld__shapes *S, bin *B) {
  tbld__strbuf V = {0};
  tbld__sb_printf(J, "\"accessors\":[");
  for (size_t i = 0; i < S->n; i++) {
    const tbld_mesh *m = S->s[i].mesh;
    float lo[3], hi[3];
    size_t at = B->n;
    if (!shape_data(B, S->s + i, S->origin, lo, hi)) {
      free(V.s);
      return 0;
    }
    tbld__sb_printf(J, "%s{\"bufferView\":%zu,\"componentType\":5126,\"count\":%zu,\"type\":\"VEC3\",\"min\":",
                    i ? "," : "", 2 * i, m->nv);
    json_floats(J, lo, 3);
    tbld__sb_printf(J, ",\"max\":");
    json_floats(J, hi, 3);
    tbld__sb_printf(J, "},{\"bufferView\":%zu,\"componentType\":5125,\"count\":%zu,\"type\":\"SCALAR\"}",
                    2 * i + 1, 3 * m->nt);
    tbld__sb_printf(&V, "%s{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu,\"target\":34962},"
                    "{\"buffer\":0,\"byteOffset\":%zu,\"byteLength\":%zu,\"target\":34963}", i ? "," : "", at,
                    12 * m->nv, at + 12 * m->nv, 12 * m->nt);
  }
  tbld__sb_printf(J, "],\"bufferViews\":[%s],\"buffers\":[{\"byteLength\":%zu}]}", V.s ? V.s : "", B->n);
  int ok = !V.oom;
  free(V.s);
  return ok;
}

/* The .glb: header, the JSON chunk (padded with spaces), the binary chunk (padded with zeros). */
static void write_glb(FILE *f, const tbld__strbuf *J, const bin *B) {
  size_t jn = (J->len + 3) & ~(size_t)3, bn = (B->n + 3) & ~(size_t)3;
  unsigned char h[12];
  tbld__put_u32(h, 0x46546C67u), tbld__put_u32(h + 4, 2), tbld__put_u32(h + 8, (uint32_t)(12 + 8 + jn + 8 + bn));
  fwrite(h, 1, 12, f);
  tbld__put_u32(h, (uint32_t)jn), tbld__put_u32(h + 4, 0x4E4F534Au);
  fwrite(h, 1, 8, f);
  fwrite(J->s, 1, J->len, f);
  for (size_t k = J->len; k < jn; k++) fputc(' ', f);
  tbld__put_u32(h, (uint32_t)bn), tbld__put_u32(h + 4, 0x004E4942u);
  fwrite(h, 1, 8, f);
  if (B->n) fwrite(B->b, 1, B->n, f);
  for (size_t k = B->n; k < bn; k++) fputc(0, f);
}

static int write_body(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_scene_options *opts) {
  tbld_scene_options o;
  int rc = tbld__scene_take(ctx, opts, mesh, path, &o);
  tbld__shapes S = {0};
  if (rc == TBLD_OK) rc = tbld__scene_shapes(ctx, mesh, &o, &S);
  if (rc != TBLD_OK) return rc;
  tbld__scene_precision_warning(ctx, mesh, S.origin, path);
  tbld__strbuf J = {0};
  bin B = {0};
  int index[TBLD_MATERIAL_COUNT];
  locale_t old = tbld__use_c_locale();
  json_asset(&J, &S, &o);
  json_materials(&J, &S, &o, index);
  json_meshes(&J, &S, index);
  int ok = json_buffers(&J, &S, &B) && !J.oom;
  tbld__restore_locale(old);
  if (!ok || J.len + B.n > UINT32_MAX - 64)
    rc = tbld__error(ctx, ok ? TBLD_EUNSUPPORTED : TBLD_ENOMEM, "%s: %s", path,
                     ok ? "the scene exceeds the 4 GiB of a .glb" : "out of memory");
  else if ((rc = tbld__progress(ctx, 0.5)) == TBLD_OK) {
    tbld__afile af;
    if ((rc = tbld__afile_open(ctx, &af, path)) == TBLD_OK) {
      write_glb(af.f, &J, &B);
      rc = tbld__afile_commit(ctx, &af);
    }
  }
  free(J.s), free(B.b);
  tbld__scene_shapes_free(&S);
  return rc;
}

int tbld_scene_write_gltf(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_scene_options *opts) {
  TBLD_CHECK_ARG(ctx, mesh && path, "mesh or path is NULL");
  return TBLD__STAGE(ctx, "writing scene", write_body(ctx, mesh, path, opts));
}
