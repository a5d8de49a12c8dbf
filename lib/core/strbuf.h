/* A growable string for building JSON and text output. */
#ifndef TBLD_CORE_STRBUF_H
#define TBLD_CORE_STRBUF_H

#include <stddef.h>
#include "internal.h"

typedef struct {
  char *s;
  size_t len, cap;
  int oom;  /* set once an allocation failed; later appends are ignored */
} tbld__strbuf;

void tbld__sb_printf(tbld__strbuf *b, const char *fmt, ...) TBLD_PRINTF(2, 3);
/* Appends s as a JSON string literal (quotes and escapes). */
void tbld__sb_json_string(tbld__strbuf *b, const char *s);
/* Shortest "%.Ng" (N = 15..17) that reads back exactly; buf has >= 32 bytes. C locale assumed. */
const char *tbld__fmt_double(char *buf, size_t n, double x);
/* Appends a double so that JSON parsers read back the same value (17 significant digits, no NaN). */
void tbld__sb_json_double(tbld__strbuf *b, double x);

#endif /* TBLD_CORE_STRBUF_H */
