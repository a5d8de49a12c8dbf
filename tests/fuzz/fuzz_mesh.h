/* What the mesh targets share: read a file in one format, and exercise the mesh it gives. */
#ifndef TBLD_FUZZ_MESH_H
#define TBLD_FUZZ_MESH_H
#include "fuzz.h"

/* The queries a user runs on a mesh from anywhere: its check (self-intersections included), borders and
 * parts; each must succeed on any mesh the library accepted. */
static inline void fuzz_use_mesh(tbld_context *ctx, const tbld_mesh *m) {
  tbld_check_report r = TBLD_CHECK_REPORT_INIT;
  tbld_lists *loops = NULL, *parts = NULL;
  char *json = NULL;
  if (tbld_mesh_check(ctx, m, NULL, &r) != TBLD_OK || tbld_check_report_json(ctx, &r, &json) != TBLD_OK ||
      tbld_mesh_boundary_loops(ctx, m, &loops) != TBLD_OK || tbld_mesh_components(ctx, m, &parts) != TBLD_OK) {
    fprintf(stderr, "fuzz: a query failed on an accepted mesh: %s\n", tbld_context_errmsg(ctx));
    abort();
  }
  tbld_free(json);
  tbld_lists_free(loops);
  tbld_lists_free(parts);
}

static inline void fuzz_read_mesh(const uint8_t *data, size_t size, const char *ext, int format) {
  tbld_context *ctx = fuzz_ctx();
  const char *path = fuzz_file(data, size, ext);
  tbld_read_options o = TBLD_READ_OPTIONS_INIT;
  o.format = format;
  o.weld = size && (data[0] & 1);
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_read(ctx, path, &o, &m);
  fuzz_expect_message(ctx, rc);
  if (rc == TBLD_OK) fuzz_use_mesh(ctx, m);
  tbld_mesh_free(m);
}
#endif
