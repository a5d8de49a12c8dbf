/* Internal interface of the mesh readers and writers: atomic output files, C-locale numbers, text lexer. */
#ifndef TBLD_IO_INTERNAL_H
#define TBLD_IO_INTERNAL_H

#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "../core/builder.h"
#include "../core/internal.h"
#include "../model/contours_internal.h"
#include "../core/strbuf.h"

/* ---- output ---- */

/* A file written to a temporary beside its final path and renamed into place on commit. */
typedef struct {
  FILE *f;
  char *path;     /* final path */
  char *tmppath;  /* temporary */
} tbld__afile;

int tbld__afile_open(tbld_context *ctx, tbld__afile *af, const char *path);
/* Flushes and closes the temporary, to be renamed by a later commit (many files written before any is renamed);
 * on failure removes it and records the error. */
int tbld__afile_close(tbld_context *ctx, tbld__afile *af);
/* Flushes, closes (unless closed) and renames; on any failure removes the temporary and records the error. */
int tbld__afile_commit(tbld_context *ctx, tbld__afile *af);
/* Closes and removes the temporary (after an error). */
void tbld__afile_abort(tbld__afile *af);

/* What every writer gets: the stream, the mesh, the origin to subtract (0,0,0 when unused). */
typedef struct {
  FILE *f;
  const tbld_mesh *mesh;
  int use_origin;
  double origin[3];
  int float32;
  const char *mtl_name; /* OBJ: the MTL file beside it, as named in the OBJ (NULL: none) */
} tbld__wjob;


int tbld__write_ply(tbld_context *ctx, const tbld__wjob *w);
/* The material of an ITU name, bare or "itu_" prefixed (n bytes at s); -1 for any other (read_text.c). */
int tbld__material_from_token(const char *s, size_t n);
int tbld__write_obj(tbld_context *ctx, const tbld__wjob *w);
int tbld__write_mtl(tbld_context *ctx, const tbld__wjob *w);
int tbld__write_stl(tbld_context *ctx, const tbld__wjob *w);
int tbld__write_off(tbld_context *ctx, const tbld__wjob *w);
int tbld__write_vrml(tbld_context *ctx, const tbld__wjob *w);

/* ---- input ---- */

/* Readers of the contour formats : each fills the builder; path is for messages. */
int tbld__read_contours_dxf(tbld_context *ctx, const char *path, const char *data, size_t size, const char *layer,
                            tbld__cbuild *b);
int tbld__read_contours_text(tbld_context *ctx, const char *path, const char *data, size_t size, tbld__cbuild *b);
int tbld__read_contours_ogr(tbld_context *ctx, const char *path, const char *layer, const char *elev_attr,
                            tbld__cbuild *b);

/* The CRS (malloc'd WKT) in the .prj beside path (same stem), or NULL if none is there or understood (prj.c). */
char *tbld__read_prj(tbld_context *ctx, const char *path);

/* What a reader fills (a labelled mesh growing, lib/core/builder.h); the dispatcher turns it into a mesh. */
typedef struct {
  tbld__lmesh m;
  int has_origin;
  double origin[3];
  const char *path;  /* for messages */
} tbld__soup;

/* The whole file in memory, NUL-terminated. */
typedef struct {
  char *data;
  size_t size;
} tbld__blob;

/* Loads a whole file (TBLD_EIO naming it when it cannot be read); free b->data. Reports the first 10 % of the
 * reading stage as it reads a regular file. */
int tbld__load_file(tbld_context *ctx, const char *path, tbld__blob *b);

/* A line-counting cursor over text. */
typedef struct {
  const char *p, *end;
  size_t line;
} tbld__lex;

/* Skips blanks (not newlines) and '#' comments when hash_comments is set. */
void tbld__lex_blank(tbld__lex *L, int hash_comments);
/* Skips to just after the next newline. */
void tbld__lex_skip_line(tbld__lex *L);
/* Skips blanks, '#' comments and newlines. */
void tbld__lex_skip_empty(tbld__lex *L);
/* At end of line (or file) after blanks? */
int tbld__lex_eol(tbld__lex *L);
/* Next whitespace-delimited token (any line) into [*s, *s+*n); 0 at end of file. Skips '#' comments if set. */
int tbld__lex_token(tbld__lex *L, int hash_comments, const char **s, size_t *n);
/* Parses a double / a signed integer from the current position (after blanks); 0 on failure. */
int tbld__lex_double(tbld__lex *L, double *out);
int tbld__lex_int(tbld__lex *L, long long *out);
/* Token equals word? */
int tbld__tok_is(const char *s, size_t n, const char *word);

/* A reader's progress at item (every 65,536th reports): the position at in b fills 10..90 % of the stage. */
int tbld__read_step(tbld_context *ctx, const tbld__blob *b, const void *at, size_t item);

int tbld__read_ply(tbld_context *ctx, const tbld__blob *b, tbld__soup *s);
int tbld__read_obj(tbld_context *ctx, const tbld__blob *b, tbld__soup *s);
int tbld__read_off(tbld_context *ctx, const tbld__blob *b, tbld__soup *s);
int tbld__read_stl(tbld_context *ctx, const tbld__blob *b, tbld__soup *s);

/* Parses "tbld_origin X Y Z" at p (a comment's text); 1 if it matched. */
/* Reads band (1-based) of a raster through GDAL, or decodes Terrain-RGB from bands 1-3 (lib/io/read_gdal.c). */
int tbld__read_gdal_grid(tbld_context *ctx, const char *path, int band, int terrain_rgb, tbld_grid **out);

int tbld__parse_origin(const char *p, const char *end, double origin[3]);

/* Little-endian stores, independent of the host's byte order (the binary writers: PLY, STL, Mitsuba, glTF). */
static inline void tbld__put_u32(unsigned char *p, uint32_t v) {
  for (int i = 0; i < 4; i++) p[i] = (unsigned char)(v >> (8 * i));
}
static inline void tbld__put_f32(unsigned char *p, float x) {
  uint32_t v;
  memcpy(&v, &x, 4);
  tbld__put_u32(p, v);
}
static inline void tbld__put_f64(unsigned char *p, double x) {
  uint64_t v;
  memcpy(&v, &x, 8);
  for (int i = 0; i < 8; i++) p[i] = (unsigned char)(v >> (8 * i));
}

#endif /* TBLD_IO_INTERNAL_H */
