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

/* Writes path by writer into a temporary left open in *af (committed by the caller). */
static int write_temp(tbld_context *ctx, const char *path, int (*writer)(tbld_context *, const tbld__wjob *),
                      tbld__wjob *w, tbld__afile *af) {
  int rc = tbld__afile_open(ctx, af, path);
  if (rc != TBLD_OK) return rc;
  w->f = af->f;
  locale_t old = tbld__use_c_locale();
  rc = writer(ctx, w);
  tbld__restore_locale(old);
  if (rc == TBLD_OK && ferror(af->f)) rc = tbld__error(ctx, TBLD_EIO, "%s: write failed", path);
  if (rc != TBLD_OK) tbld__afile_abort(af);
  return rc;
}

/* An OBJ and the MTL beside it (same stem, .mtl), both written before either replaces a file. */
static int write_obj_mtl(tbld_context *ctx, const char *path, tbld__wjob *w) {
  size_t n = strlen(path);
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  size_t stem = dot && (!slash || dot > slash) ? (size_t)(dot - path) : n;
  char *mtl = malloc(stem + 5);
  if (!mtl) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", path);
  memcpy(mtl, path, stem), memcpy(mtl + stem, ".mtl", 5);
  w->mtl_name = strrchr(mtl, '/') ? strrchr(mtl, '/') + 1 : mtl;
  tbld__afile am, ao;
  int rc = write_temp(ctx, mtl, tbld__write_mtl, w, &am);
  if (rc == TBLD_OK && (rc = write_temp(ctx, path, tbld__write_obj, w, &ao)) != TBLD_OK) tbld__afile_abort(&am);
  if (rc == TBLD_OK && (rc = tbld__afile_commit(ctx, &am)) != TBLD_OK) tbld__afile_abort(&ao);
  if (rc == TBLD_OK) rc = tbld__afile_commit(ctx, &ao);
  free(mtl);
  return rc;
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
  tbld__wjob w = {NULL, mesh, o.use_origin, {0, 0, 0}, o.float32, NULL};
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
  int rc;
  if (fmt == TBLD_FORMAT_OBJ) {
    rc = write_obj_mtl(ctx, path, &w);
  } else {
    tbld__afile af;
    rc = write_temp(ctx, path, writer, &w, &af);
    if (rc == TBLD_OK) rc = tbld__afile_commit(ctx, &af);
  }
  return rc == TBLD_OK ? tbld__ok(ctx) : rc;
}

int tbld_mesh_write(tbld_context *ctx, const tbld_mesh *mesh, const char *path, const tbld_write_options *opts) {
  TBLD_CHECK_ARG(ctx, mesh && path, "mesh or path is NULL");
  return TBLD__STAGE(ctx, "writing mesh", write_body(ctx, mesh, path, opts));
}
