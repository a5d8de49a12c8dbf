/* Reader helpers: a line-counting text cursor, C-locale number parsing, the growable soup, origin comments. */
#include <ctype.h>
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "io_internal.h"

void tbld__lex_blank(tbld__lex *L, int hash_comments) {
  while (L->p < L->end) {
    char c = *L->p;
    if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') L->p++;
    else if (hash_comments && c == '#') {
      while (L->p < L->end && *L->p != '\n') L->p++;
    } else break;
  }
}

void tbld__lex_skip_line(tbld__lex *L) {
  while (L->p < L->end && *L->p != '\n') L->p++;
  if (L->p < L->end) {
    L->p++;
    L->line++;
  }
}

void tbld__lex_skip_empty(tbld__lex *L) {
  for (;;) {
    tbld__lex_blank(L, 1);
    if (L->p >= L->end || *L->p != '\n') return;
    L->p++;
    L->line++;
  }
}

int tbld__lex_eol(tbld__lex *L) {
  tbld__lex_blank(L, 0);
  return L->p >= L->end || *L->p == '\n';
}

int tbld__lex_token(tbld__lex *L, int hash_comments, const char **s, size_t *n) {
  for (;;) {
    tbld__lex_blank(L, hash_comments);
    if (L->p >= L->end) return 0;
    if (*L->p == '\n') {
      L->p++;
      L->line++;
      continue;
    }
    break;
  }
  *s = L->p;
  while (L->p < L->end && !isspace((unsigned char)*L->p)) L->p++;
  *n = (size_t)(L->p - *s);
  return 1;
}

static int number_start(tbld__lex *L) {
  tbld__lex_blank(L, 0);
  if (L->p >= L->end) return 0;
  char c = *L->p;
  return c == '+' || c == '-' || c == '.' || isdigit((unsigned char)c) || c == 'n' || c == 'N' || c == 'i' || c == 'I';
}

int tbld__lex_double(tbld__lex *L, double *out) {
  if (!number_start(L)) return 0;
  char *e;
  *out = strtod(L->p, &e);
  if (e == L->p || e > L->end || (e < L->end && !isspace((unsigned char)*e) && *e != '/')) return 0;
  L->p = e;
  return 1;
}

int tbld__lex_int(tbld__lex *L, long long *out) {
  if (!number_start(L)) return 0;
  char *e;
  errno = 0;
  *out = strtoll(L->p, &e, 10);
  if (e == L->p || e > L->end || errno == ERANGE) return 0;
  if (e < L->end && !isspace((unsigned char)*e) && *e != '/') return 0;
  L->p = e;
  return 1;
}

int tbld__tok_is(const char *s, size_t n, const char *word) { return strlen(word) == n && !memcmp(s, word, n); }

int tbld__parse_origin(const char *p, const char *end, double origin[3]) {
  while (p < end && (*p == ' ' || *p == '\t')) p++;
  static const char key[] = "tbld_origin";
  if ((size_t)(end - p) < sizeof key - 1 || memcmp(p, key, sizeof key - 1)) return 0;
  tbld__lex L = {p + sizeof key - 1, end, 0};
  for (int k = 0; k < 3; k++)
    if (!tbld__lex_double(&L, &origin[k])) return 0;
  return 1;
}

int tbld__soup_vertex(tbld__soup *s, double x, double y, double z) {
  if (s->nv == s->vcap) {
    size_t cap = s->vcap ? 2 * s->vcap : 1024;
    double *p = realloc(s->xyz, cap * 3 * sizeof *p);
    if (!p) return TBLD_ENOMEM;
    s->xyz = p;
    s->vcap = cap;
  }
  s->xyz[3 * s->nv] = x;
  s->xyz[3 * s->nv + 1] = y;
  s->xyz[3 * s->nv + 2] = z;
  s->nv++;
  return TBLD_OK;
}

int tbld__soup_polygon(tbld__soup *s, const uint32_t *idx, size_t n, uint8_t label, int32_t object) {
  for (size_t i = 1; i + 1 < n; i++) {
    if (s->nt == s->tcap) {
      size_t cap = s->tcap ? 2 * s->tcap : 1024;
      uint32_t *t = realloc(s->tri, cap * 3 * sizeof *t);
      if (t) s->tri = t;
      uint8_t *l = realloc(s->label, cap);
      if (l) s->label = l;
      int32_t *o = realloc(s->object, cap * sizeof *o);
      if (o) s->object = o;
      if (!t || !l || !o) return TBLD_ENOMEM;
      s->tcap = cap;
    }
    s->tri[3 * s->nt] = idx[0];
    s->tri[3 * s->nt + 1] = idx[i];
    s->tri[3 * s->nt + 2] = idx[i + 1];
    s->label[s->nt] = label;
    s->object[s->nt] = object;
    s->nt++;
  }
  return TBLD_OK;
}

void tbld__soup_free(tbld__soup *s) {
  free(s->xyz);
  free(s->tri);
  free(s->label);
  free(s->object);
  memset(s, 0, sizeof *s);
}
