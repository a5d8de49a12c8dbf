/* tbld_mesh_write: options, format choice, C-locale numbers and the atomic output file around each writer. */
#include <ctype.h>
#include <locale.h>
#include <math.h>
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"
#include "locale_c.h"
#include "../core/versioned.h"

int tbld_format_from_path(const char *path) {
  if (!path) return TBLD_FORMAT_AUTO;
  const char *dot = strrchr(path, '.');
  const char *slash = strrchr(path, '/');
  if (!dot || (slash && dot < slash)) return TBLD_FORMAT_AUTO;
  static const struct { const char *ext; int fmt; } map[] = {
      {"ply", TBLD_FORMAT_PLY}, {"obj", TBLD_FORMAT_OBJ}, {"stl", TBLD_FORMAT_STL},
      {"off", TBLD_FORMAT_OFF}, {"wrl", TBLD_FORMAT_VRML}, {"vrml", TBLD_FORMAT_VRML}};
  for (size_t i = 0; i < sizeof map / sizeof *map; i++) {
    const char *a = dot + 1, *b = map[i].ext;
    while (*a && *b && tolower((unsigned char)*a) == *b) a++, b++;
    if (!*a && !*b) return map[i].fmt;
  }
  return TBLD_FORMAT_AUTO;
}

static int write_body(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_write_options *opts) {
  tbld_write_options o;
  if (tbld__take_write_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  int fmt = o.format == TBLD_FORMAT_AUTO ? tbld_format_from_path(path) : o.format;
  int (*writer)(tbld_context *, const tbld__wjob *) = NULL;
  switch (fmt) {
    case TBLD_FORMAT_PLY: writer = tbld__write_ply; break;
    case TBLD_FORMAT_OBJ: writer = tbld__write_obj; break;
    case TBLD_FORMAT_STL: writer = tbld__write_stl; break;
    case TBLD_FORMAT_OFF: writer = tbld__write_off; break;
    case TBLD_FORMAT_VRML: writer = tbld__write_vrml; break;
    default:
      return tbld__error(ctx, TBLD_EUNSUPPORTED,
                         "%s: unknown output format (use .ply, .obj, .stl, .off or .wrl, or set the format)", path);
  }
  if (o.use_origin && !(isfinite(o.origin[0]) && isfinite(o.origin[1]) && isfinite(o.origin[2])))
    return tbld__error(ctx, TBLD_EINVAL, "%s: the local origin is not finite", path);
  tbld__wjob w = {NULL, mesh, o.use_origin, {0, 0, 0}, o.float32};
  if (o.use_origin) memcpy(w.origin, o.origin, sizeof w.origin);
  if (mesh->nv && (fmt == TBLD_FORMAT_STL || (fmt == TBLD_FORMAT_PLY && o.float32))) {
    double b[6];
    tbld_mesh_bbox(ctx, mesh, b);
    double big = 0;
    for (int k = 0; k < 6; k++) big = fmax(big, fabs(b[k] - w.origin[k % 3]));
    if (big > 1e5)
      tbld__log(ctx, TBLD_LOG_WARNING,
                "%s: coordinates up to %.0f stored as float32 lose precision; set a local origin", path, big);
  }
  tbld__afile af;
  int rc = tbld__afile_open(ctx, &af, path);
  if (rc != TBLD_OK) return rc;
  w.f = af.f;
  locale_t old = tbld__use_c_locale();
  rc = writer(ctx, &w);
  tbld__restore_locale(old);
  if (rc == TBLD_OK && ferror(af.f)) rc = tbld__error(ctx, TBLD_EIO, "%s: write failed", path);
  if (rc != TBLD_OK) {
    tbld__afile_abort(&af);
    return rc;
  }
  rc = tbld__afile_commit(ctx, &af);
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_mesh_write(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_write_options *opts) {
  TBLD_CHECK_ARG(ctx, mesh && path, "mesh or path is NULL");
  return TBLD__STAGE(ctx, "writing mesh", write_body(ctx, mesh, path, opts));
}
