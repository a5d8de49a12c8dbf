/* Public structs at the caller's version: every _init(), the generic copy and check, and one typed wrapper per
 * struct, all from one table (structs.h) with one size list and one static copy of the defaults per struct. */
#include <string.h>

#include "versioned.h"

/* "check_options" -> "check options" */
static void human(const char *name, char *buf, size_t n) {
  size_t i = 0;
  for (; name[i] && i + 1 < n; i++) buf[i] = name[i] == '_' ? ' ' : name[i];
  buf[i] = 0;
}

static int check(tbld_context *ctx, const char *name, const char *macro, const void *s, unsigned int current) {
  unsigned int v;
  if (!s) return TBLD_OK;
  memcpy(&v, s, sizeof v); /* version is every struct's first field */
  if (v >= 1 && v <= current) return TBLD_OK;
  char what[64];
  human(name, what, sizeof what);
  return tbld__error(ctx, TBLD_EINVAL, "%s: version %u, but this library knows versions 1 to %u (initialise it "
                     "with TBLD_%s_INIT or tbld_%s_init())", what, v, current, macro, name);
}

static int take(tbld_context *ctx, const char *name, const char *macro, const void *in, void *out, const void *defaults,
                const size_t *sizes, unsigned int current) {
  memcpy(out, defaults, sizes[current - 1]);
  if (!in) return TBLD_OK;
  if (check(ctx, name, macro, in, current) != TBLD_OK) return TBLD_EINVAL;
  unsigned int v;
  memcpy(&v, in, sizeof v);
  memcpy(out, in, sizes[v - 1]);
  memcpy(out, &current, sizeof current);
  return TBLD_OK;
}

/* The public tbld_NAME_init(s, version): exactly that version's size written, from the static defaults
 * (padding zero, so a binding can measure it: bindings/python/terrabld/_lib.py), with version set. */
static int init(void *s, unsigned int version, const void *defaults, const size_t *sizes, unsigned int current) {
  if (!s || version < 1 || version > current) return TBLD_EINVAL;
  memcpy(s, defaults, sizes[version - 1]);
  memcpy(s, &version, sizeof version);
  return TBLD_OK;
}

static void give(void *s, const void *full, const size_t *sizes) {
  unsigned int v;
  if (!s) return;
  memcpy(&v, s, sizeof v);
  memcpy(s, full, sizes[v - 1]);
  memcpy(s, &v, sizeof v);
}

#define TBLD__VERSIONED_FN(NAME, MACRO, ...)                                                               \
  static const size_t NAME##_sizes[] = TBLD__SIZES(NAME, __VA_ARGS__);                                     \
  _Static_assert(sizeof NAME##_sizes / sizeof(size_t) == TBLD__CURRENT(MACRO),                             \
                 "tbld_" #NAME ": one size per version");                                                 \
  static const tbld_##NAME NAME##_defaults = TBLD_##MACRO##_INIT;                                          \
  int tbld_##NAME##_init(tbld_##NAME *s, unsigned int version) {                                           \
    return init(s, version, &NAME##_defaults, NAME##_sizes, TBLD__CURRENT(MACRO));                         \
  }                                                                                                        \
  int tbld__take_##NAME(tbld_context *ctx, const tbld_##NAME *in, tbld_##NAME *out) {                      \
    return take(ctx, #NAME, #MACRO, in, out, &NAME##_defaults, NAME##_sizes, TBLD__CURRENT(MACRO));        \
  }                                                                                                        \
  int tbld__check_##NAME(tbld_context *ctx, const tbld_##NAME *s) {                                        \
    return check(ctx, #NAME, #MACRO, s, TBLD__CURRENT(MACRO));                                                   \
  }                                                                                                        \
  void tbld__give_##NAME(tbld_##NAME *s, const tbld_##NAME *full) { give(s, full, NAME##_sizes); }
TBLD__STRUCTS(TBLD__VERSIONED_FN)
