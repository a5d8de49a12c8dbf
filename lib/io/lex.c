/* Reader helpers: a line-counting text cursor, C-locale number parsing, origin comments. */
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

