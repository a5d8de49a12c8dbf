/* The diffraction edges' writer: CSV (a header row, one edge a row) or JSON, chosen by the extension. */
#include <stdlib.h>
#include <string.h>

#include "locale_c.h"
#include "io_internal.h"

static const char *const columns =
    "x0,y0,z0,x1,y1,z1,wedge_deg,label0,label1,material0,material1,nx0,ny0,nz0,nx1,ny1,nz1,face0,face1,v0,v1";

static void csv_row(tbld__strbuf *b, const tbld_edge *e) {
  char s[40];
  for (int k = 0; k < 6; k++) tbld__sb_printf(b, "%s,", tbld__fmt_double(s, sizeof s, e->p[k / 3][k % 3]));
  tbld__sb_printf(b, "%s,%s,%s,%s,%s", tbld__fmt_double(s, sizeof s, e->wedge_deg), tbld_label_name(e->label[0]),
                  tbld_label_name(e->label[1]), tbld_material_name(e->material[0]), tbld_material_name(e->material[1]));
  for (int k = 0; k < 6; k++) tbld__sb_printf(b, ",%s", tbld__fmt_double(s, sizeof s, e->normal[k / 3][k % 3]));
  tbld__sb_printf(b, ",%u,%u,%u,%u\n", e->face[0], e->face[1], e->v[0], e->v[1]);
}

static void json_vec(tbld__strbuf *b, const char *name, const double *v) {
  tbld__sb_printf(b, "\"%s\":[", name);
  for (int k = 0; k < 3; k++) tbld__sb_printf(b, k ? "," : ""), tbld__sb_json_double(b, v[k]);
  tbld__sb_printf(b, "],");
}

static void json_item(tbld__strbuf *b, const tbld_edge *e, int first) {
  tbld__sb_printf(b, "%s\n  {", first ? "" : ",");
  json_vec(b, "p0", e->p[0]), json_vec(b, "p1", e->p[1]);
  tbld__sb_printf(b, "\"wedge_deg\":");
  tbld__sb_json_double(b, e->wedge_deg);
  tbld__sb_printf(b, ",\"labels\":[\"%s\",\"%s\"],\"materials\":[\"%s\",\"%s\"],", tbld_label_name(e->label[0]),
                  tbld_label_name(e->label[1]), tbld_material_name(e->material[0]), tbld_material_name(e->material[1]));
  json_vec(b, "n0", e->normal[0]), json_vec(b, "n1", e->normal[1]);
  tbld__sb_printf(b, "\"faces\":[%u,%u],\"vertices\":[%u,%u]}", e->face[0], e->face[1], e->v[0], e->v[1]);
}

int tbld_edges_write(tbld_context *ctx, const tbld_edges *edges, const char *path) {
  TBLD_CHECK_ARG(ctx, edges && path, "edges or path is NULL");
  size_t n = strlen(path);
  int json = n > 5 && !strcmp(path + n - 5, ".json");
  if (!json && !(n > 4 && !strcmp(path + n - 4, ".csv")))
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: unknown edge file format (use .csv or .json)", path);
  const tbld_edge *e = tbld_edges_items(ctx, edges);
  size_t ne = tbld_edges_count(ctx, edges);
  tbld__strbuf b = {0};
  locale_t old = tbld__use_c_locale();
  if (json) tbld__sb_printf(&b, "{\"generator\":\"libterrabld %s\",\"count\":%zu,\"edges\":[", TBLD_VERSION_STRING, ne);
  else tbld__sb_printf(&b, "%s\n", columns);
  for (size_t i = 0; i < ne; i++) {
    if (json) json_item(&b, e + i, i == 0);
    else csv_row(&b, e + i);
  }
  if (json) tbld__sb_printf(&b, "\n]}\n");
  tbld__restore_locale(old);
  if (b.oom) {
    free(b.s);
    return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", path);
  }
  tbld__afile af;
  int rc = tbld__afile_open(ctx, &af, path);
  if (rc == TBLD_OK) {
    fwrite(b.s, 1, b.len, af.f);
    rc = tbld__afile_commit(ctx, &af);
  }
  free(b.s);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}
