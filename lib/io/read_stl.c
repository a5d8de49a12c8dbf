/* STL reader: binary (by exact size) and ASCII; the dispatcher welds the unshared corners afterwards. */
#include <string.h>

#include "io_internal.h"

static float get_f32(const unsigned char *p) {
  uint32_t v = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
  float f;
  memcpy(&f, &v, 4);
  return f;
}

static int add_triangle(tbld__soup *s, const double *p) {
  for (int k = 0; k < 3; k++)
    if (tbld__lmesh_vertex(&s->m, p[3 * k], p[3 * k + 1], p[3 * k + 2]) != TBLD_OK) return TBLD_ENOMEM;
  uint32_t idx[3] = {(uint32_t)s->m.nv - 3, (uint32_t)s->m.nv - 2, (uint32_t)s->m.nv - 1};
  return tbld__lmesh_polygon(&s->m, idx, 3, TBLD_LABEL_UNKNOWN, -1);
}

static int read_binary(tbld_context *ctx, const tbld__blob *b, tbld__soup *s, uint32_t n) {
  /* the header may carry a recorded origin */
  char head[81];
  memcpy(head, b->data, 80);
  head[80] = '\0';
  if (tbld__parse_origin(head, head + strnlen(head, 80), s->origin)) s->has_origin = 1;
  const unsigned char *p = (const unsigned char *)b->data + 84;
  for (uint32_t i = 0; i < n; i++, p += 50) {
    if (tbld__read_step(ctx, b, p, i) != TBLD_OK) return TBLD_ECANCELED;
    double v[9];
    for (int k = 0; k < 9; k++) v[k] = get_f32(p + 12 + 4 * k);
    if (add_triangle(s, v) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
  }
  return TBLD_OK;
}

static int expect(tbld__lex *L, const char *word) {
  const char *t;
  size_t n;
  return tbld__lex_token(L, 0, &t, &n) && tbld__tok_is(t, n, word);
}

static int read_ascii(tbld_context *ctx, const tbld__blob *b, tbld__soup *s) {
  tbld__lex L = {b->data, b->data + b->size, 1};
  const char *t;
  size_t n;
  int solids = 0;
  for (size_t item = 0; tbld__lex_token(&L, 0, &t, &n); item++) {
    if (tbld__read_step(ctx, b, L.p, item) != TBLD_OK) return TBLD_ECANCELED;
    if (tbld__tok_is(t, n, "solid")) {
      solids++;
      tbld__lex_skip_line(&L); /* the name */
      continue;
    }
    if (tbld__tok_is(t, n, "endsolid")) {
      tbld__lex_skip_line(&L);
      continue;
    }
    if (!tbld__tok_is(t, n, "facet") || !solids)
      return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: expected 'facet' or 'endsolid', found '%.*s'", s->path, L.line,
                         (int)(n > 40 ? 40 : n), t);
    double nrm, v[9];
    if (!expect(&L, "normal") || !tbld__lex_double(&L, &nrm) || !tbld__lex_double(&L, &nrm) ||
        !tbld__lex_double(&L, &nrm) || !expect(&L, "outer") || !expect(&L, "loop"))
      return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: malformed 'facet normal X Y Z / outer loop'", s->path, L.line);
    for (int k = 0; k < 3; k++)
      if (!expect(&L, "vertex") || !tbld__lex_double(&L, &v[3 * k]) || !tbld__lex_double(&L, &v[3 * k + 1]) ||
          !tbld__lex_double(&L, &v[3 * k + 2]))
        return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: a facet needs three 'vertex X Y Z' lines", s->path, L.line);
    if (!expect(&L, "endloop") || !expect(&L, "endfacet"))
      return tbld__error(ctx, TBLD_EFORMAT, "%s: line %zu: expected 'endloop' and 'endfacet' (only triangles are allowed)",
                         s->path, L.line);
    if (add_triangle(s, v) != TBLD_OK) return tbld__error(ctx, TBLD_ENOMEM, "%s: out of memory", s->path);
  }
  if (!solids) return tbld__error(ctx, TBLD_EFORMAT, "%s: not an STL file (no 'solid')", s->path);
  return TBLD_OK;
}

int tbld__read_stl(tbld_context *ctx, const tbld__blob *b, tbld__soup *s) {
  if (b->size >= 84) {
    const unsigned char *p = (const unsigned char *)b->data + 80;
    uint32_t n = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    if (84 + 50 * (uint64_t)n == b->size) return read_binary(ctx, b, s, n);
  }
  const char *t = b->data + strspn(b->data, " \t\r\n");
  if (!strncmp(t, "solid", 5)) return read_ascii(ctx, b, s);
  if (b->size >= 84) {
    const unsigned char *p = (const unsigned char *)b->data + 80;
    uint32_t n = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
    return tbld__error(ctx, TBLD_EFORMAT, "%s: binary STL header says %u triangles (%llu bytes) but the file has %zu bytes",
                       s->path, n, 84 + 50 * (unsigned long long)n, b->size);
  }
  return tbld__error(ctx, TBLD_EFORMAT, "%s: too short for a binary STL (%zu bytes) and not ASCII STL", s->path, b->size);
}
