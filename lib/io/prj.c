/* The .prj file beside a data file: its CRS, read as WKT or any input the CRS code understands. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"

char *tbld__read_prj(tbld_context *ctx, const char *path) {
  size_t n = strlen(path);
  const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
  size_t stem = dot && (!slash || dot > slash) ? (size_t)(dot - path) : n;
  char *prj = malloc(stem + 5);
  if (!prj) return NULL;
  memcpy(prj, path, stem);
  memcpy(prj + stem, ".prj", 5);
  char *wkt = NULL;
  FILE *f = fopen(prj, "rb");
  if (f) {
    char text[16384];
    size_t k = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[k] = 0;
    tbld_context *quiet = NULL; /* a .prj we cannot parse is a warning, not an error of the read */
    if (tbld_context_new(&quiet) != TBLD_OK || tbld__crs_to_wkt(quiet, text, &wkt) != TBLD_OK)
      tbld__log(ctx, TBLD_LOG_WARNING, "%s: CRS not understood, ignored", prj);
    tbld_context_free(quiet);
  }
  free(prj);
  return wkt;
}
