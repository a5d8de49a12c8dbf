/* tbld_mesh_read: options, loading the file, choosing the reader, checking and welding the result. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../core/geom.h"
#include "io_internal.h"
#include "locale_c.h"
#include "../core/versioned.h"

enum { CHUNK = 16 << 20 }; /* bytes read between two progress reports */
/* What a pipe or a device may send before it is refused (/dev/zero would fill the memory). */
#define PIPE_LIMIT ((size_t)1 << 30)

int tbld__load_file(tbld_context *ctx, const char *path, tbld__blob *b) {
  memset(b, 0, sizeof *b);
  struct stat st;
  if (stat(path, &st) != 0) return tbld__error(ctx, TBLD_EIO, "%s: cannot open: %s", path, strerror(errno));
  if (S_ISDIR(st.st_mode)) return tbld__error(ctx, TBLD_EIO, "%s: is a directory, not a mesh file", path);
  FILE *f = fopen(path, "rb");
  if (!f) return tbld__error(ctx, TBLD_EIO, "%s: cannot open: %s", path, strerror(errno));
  size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size : 0, n = 0;
  char *data = malloc(cap + 1);
  int oom = !data;
  while (!oom) {
    if (n == cap) { /* a pipe, or a file that grew: read on */
      size_t limit = ctx && ctx->test.pipe_limit > 0 ? (size_t)ctx->test.pipe_limit : PIPE_LIMIT;
      if (!S_ISREG(st.st_mode) && cap >= limit) {
        fclose(f);
        free(data);
        return tbld__error(ctx, TBLD_EFORMAT, "%s: not a regular file, and it sent more than %zu MiB: refused (give "
                           "a file)", path, limit >> 20);
      }
      size_t nc = cap ? 2 * cap : 65536;
      char *d = realloc(data, nc + 1);
      if (!d) {
        oom = 1;
        break;
      }
      data = d;
      cap = nc;
    }
    size_t want = cap - n < CHUNK ? cap - n : CHUNK;
    size_t got = fread(data + n, 1, want, f);
    n += got;
    if (got == 0) break;
    if (S_ISREG(st.st_mode) && tbld__progress(ctx, 0.1 * (double)n / (double)(cap ? cap : 1)) != TBLD_OK) {
      fclose(f);
      free(data);
      return TBLD_ECANCELED;
    }
  }
  int err = ferror(f);
  fclose(f);
  if (oom) {
    free(data);
    return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory reading the file", path);
  }
  if (err) {
    free(data);
    return tbld__error(ctx, TBLD_EIO, "%s: read error", path);
  }
  data[n] = '\0';
  b->data = data;
  b->size = n;
  return TBLD_OK;
}

int tbld__read_step(tbld_context *ctx, const tbld__blob *b, const void *at, size_t item) {
  if (item & 0xffff) return TBLD_OK;
  return tbld__progress(ctx, 0.1 + 0.8 * (double)((const char *)at - b->data) / (double)(b->size ? b->size : 1));
}

/* Guesses a format from the first bytes when the extension says nothing. */
static int sniff(const tbld__blob *b) {
  if (b->size >= 4 && !memcmp(b->data, "ply", 3) && (b->data[3] == '\n' || b->data[3] == '\r')) return TBLD_FORMAT_PLY;
  const char *t = b->data + strspn(b->data, " \t\r\n");
  size_t tl = strcspn(t, " \t\r\n");
  if (tl >= 3 && tl <= 6 && !memcmp(t + tl - 3, "OFF", 3)) return TBLD_FORMAT_OFF;
  if (b->size >= 84) {
    uint32_t n = (uint32_t)(unsigned char)b->data[80] | (uint32_t)(unsigned char)b->data[81] << 8 |
                 (uint32_t)(unsigned char)b->data[82] << 16 | (uint32_t)(unsigned char)b->data[83] << 24;
    if (84 + 50 * (uint64_t)n == b->size) return TBLD_FORMAT_STL;
  }
  if (tl == 5 && !memcmp(t, "solid", 5)) return TBLD_FORMAT_STL;
  return TBLD_FORMAT_AUTO;
}

static int read_body(tbld_context *ctx, const char *path, const tbld_read_options *opts, tbld_mesh **out) {
  tbld_read_options o;
  if (tbld__take_read_options(ctx, opts, &o) != TBLD_OK) return TBLD_EINVAL;
  int fmt = o.format != TBLD_FORMAT_AUTO ? o.format : tbld_format_from_path(path);
  if (fmt == TBLD_FORMAT_VRML)
    return tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: VRML is an output format only; read PLY, OBJ, OFF or STL", path);
  tbld__blob b;
  int rc = tbld__load_file(ctx, path, &b);
  if (rc != TBLD_OK) return rc;
  if (fmt == TBLD_FORMAT_AUTO) fmt = sniff(&b);
  int (*reader)(tbld_context *, const tbld__blob *, tbld__soup *) = NULL;
  switch (fmt) {
    case TBLD_FORMAT_PLY: reader = tbld__read_ply; break;
    case TBLD_FORMAT_OBJ: reader = tbld__read_obj; break;
    case TBLD_FORMAT_OFF: reader = tbld__read_off; break;
    case TBLD_FORMAT_STL: reader = tbld__read_stl; break;
    default:
      free(b.data);
      if (fmt == TBLD_FORMAT_AUTO)
        return tbld__error(ctx, TBLD_EFORMAT, "%s: unknown mesh format (not PLY, OFF or STL by content; "
                                              "name it .ply, .obj, .off or .stl)", path);
      return tbld__error(ctx, TBLD_EINVAL, "%s: format %d is not a readable format", path, fmt);
  }
  tbld__soup s;
  memset(&s, 0, sizeof s);
  s.path = path;
  locale_t old = tbld__use_c_locale();
  rc = reader(ctx, &b, &s);
  tbld__restore_locale(old);
  free(b.data);
  if (rc == TBLD_OK) {
    for (size_t i = 0; i < 3 * s.m.nv; i++)
      if (!isfinite(s.m.xyz[i]) || fabs(s.m.xyz[i]) > TBLD__MAX_COORD) {
        rc = tbld__error(ctx, TBLD_EFORMAT, "%s: vertex %zu has a%s coordinate (%g)", path, i / 3,
                         isfinite(s.m.xyz[i]) ? "n absurd (beyond 1e9 m)" : " non-finite", s.m.xyz[i]);
        break;
      }
  }
  if (rc == TBLD_OK && fmt == TBLD_FORMAT_STL && !s.m.nt) /* an STL is its triangles: none is no STL */
    rc = tbld__error(ctx, TBLD_EFORMAT, "%s: the STL has no triangle", path);
  if (rc == TBLD_OK && s.m.nv > UINT32_MAX)
    rc = tbld__error(ctx, TBLD_EUNSUPPORTED, "%s: %zu vertices exceed the 32-bit index range", path, s.m.nv);
  tbld_mesh *m = NULL;
  if (rc == TBLD_OK && !(m = tbld__lmesh_mesh(&s.m)))
    rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory for %zu vertices", path, s.m.nv);
  if (rc == TBLD_OK) {
    if (s.has_origin && o.apply_origin)
      for (size_t i = 0; i < s.m.nv; i++)
        for (int k = 0; k < 3; k++) m->xyz[3 * i + k] += s.origin[k];
    if (o.weld || fmt == TBLD_FORMAT_STL) {
      rc = tbld__progress(ctx, 0.9);
      tbld_mesh *w = NULL;
      if (rc == TBLD_OK && tbld__mesh_weld(m, &w) != TBLD_OK)
        rc = tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory welding", path);
      tbld_mesh_free(m);
      m = w;
    }
  }
  tbld__lmesh_free(&s.m);
  if (rc != TBLD_OK) {
    tbld_mesh_free(m);
    return rc;
  }
  *out = m;
  return tbld__ok(ctx);
}

int tbld_mesh_read(tbld_context *ctx, const char *path, const tbld_read_options *opts, tbld_mesh **out) {
  TBLD_CHECK_ARG(ctx, path && out, "path or out is NULL");
  *out = NULL;
  return TBLD__STAGE(ctx, "reading mesh", read_body(ctx, path, opts, out));
}
