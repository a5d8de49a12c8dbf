/* A growable string for building JSON and text output. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

#include "strbuf.h"

static int grow(tbld__strbuf *b, size_t need) {
  if (b->oom) return 0;
  if (tbld__grow((void **)&b->s, &b->cap, b->len + need + 1, 1)) return 1;
  b->oom = 1;
  return 0;
}

void tbld__sb_printf(tbld__strbuf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0 || !grow(b, (size_t)n)) return;
  va_start(ap, fmt);
  vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
  va_end(ap);
  b->len += (size_t)n;
}

void tbld__sb_json_string(tbld__strbuf *b, const char *s) {
  tbld__sb_printf(b, "\"");
  for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
    if (*p == '"' || *p == '\\') tbld__sb_printf(b, "\\%c", *p);
    else if (*p < 0x20) tbld__sb_printf(b, "\\u%04x", *p);
    else tbld__sb_printf(b, "%c", *p);
  }
  tbld__sb_printf(b, "\"");
}

const char *tbld__fmt_double(char *buf, size_t n, double x) {
  for (int prec = 15; prec <= 17; prec++) {
    snprintf(buf, n, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) break;
  }
  return buf;
}

void tbld__sb_json_double(tbld__strbuf *b, double x) {
  if (!isfinite(x)) {
    tbld__sb_printf(b, "null");
    return;
  }
  char buf[40];
  tbld__sb_printf(b, "%s", tbld__fmt_double(buf, sizeof buf, x));
}
