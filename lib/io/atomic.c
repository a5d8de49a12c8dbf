/* Output files that appear whole or not at all: write to a temporary beside the target, then rename. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io_internal.h"

int tbld__afile_open(tbld_context *ctx, tbld__afile *af, const char *path) {
  memset(af, 0, sizeof *af);
  size_t n = strlen(path);
  af->path = malloc(n + 1);
  af->tmppath = malloc(n + 16);
  if (!af->path || !af->tmppath) {
    tbld__afile_abort(af);
    return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", path);
  }
  memcpy(af->path, path, n + 1);
  snprintf(af->tmppath, n + 16, "%s.tmp.XXXXXX", path);
  int fd = mkstemp(af->tmppath);
  if (fd < 0) {
    int err = errno;
    free(af->tmppath);
    af->tmppath = NULL;
    tbld__afile_abort(af);
    return tbld__error(ctx, TBLD_EIO, "%s: cannot create the output file: %s", path, strerror(err));
  }
  af->f = fdopen(fd, "wb");
  if (!af->f) {
    int err = errno;
    close(fd);
    tbld__afile_abort(af);
    return tbld__error(ctx, TBLD_EIO, "%s: cannot open the output file: %s", path, strerror(err));
  }
  return TBLD_OK;
}

/* Flushes, syncs and closes the temporary; 0 and errno in *err on failure. */
static int finish(tbld__afile *af, int *err) {
  int bad = ferror(af->f);
  *err = errno;
  if (fflush(af->f) != 0) { bad = 1; *err = errno; }
  if (fsync(fileno(af->f)) != 0 && errno != EINVAL) { bad = 1; *err = errno; }
  if (fclose(af->f) != 0) { bad = 1; *err = errno; }
  af->f = NULL;
  return !bad;
}

int tbld__afile_close(tbld_context *ctx, tbld__afile *af) {
  int err = 0;
  if (finish(af, &err)) return TBLD_OK;
  int rc = tbld__error(ctx, TBLD_EIO, "%s: write failed: %s", af->path, strerror(err));
  tbld__afile_abort(af);
  return rc;
}

int tbld__afile_commit(tbld_context *ctx, tbld__afile *af) {
  int err = 0, bad = af->f ? !finish(af, &err) : 0;
  if (!bad) {
    /* mkstemp makes the file 0600; give it the usual permissions a new file would get */
    mode_t mask = umask(0);
    umask(mask);
    chmod(af->tmppath, 0666 & ~mask);
    if (rename(af->tmppath, af->path) != 0) { bad = 1; err = errno; }
  }
  if (bad) {
    int rc = tbld__error(ctx, TBLD_EIO, "%s: write failed: %s", af->path, strerror(err));
    tbld__afile_abort(af);
    return rc;
  }
  free(af->path);
  free(af->tmppath);
  memset(af, 0, sizeof *af);
  return TBLD_OK;
}

void tbld__afile_abort(tbld__afile *af) {
  if (af->f) fclose(af->f);
  if (af->tmppath) remove(af->tmppath);
  free(af->path);
  free(af->tmppath);
  memset(af, 0, sizeof *af);
}
