/* Every public struct's _init() from one table: defaults for the version the caller was built against. */
#include <stddef.h>
#include <string.h>

#include "internal.h"
#include "structs.h"

/* tbld_NAME_init(s, version): 1 <= version <= the current one; the defaults of that version's fields, with
 * version set; TBLD_EINVAL else (s untouched). Exactly that version's size is written, from a static copy
 * of the defaults (padding zero), so a binding can measure it (bindings/python/terrabld/_lib.py). */
#define TBLD__INIT_FN(NAME, MACRO, ...)                                                                  \
  int tbld_##NAME##_init(tbld_##NAME *s, unsigned int version) {                                         \
    static const size_t sizes[] = TBLD__SIZES(NAME, __VA_ARGS__);                                        \
    _Static_assert(sizeof sizes / sizeof(size_t) == TBLD__CURRENT(MACRO),                              \
                   "tbld_" #NAME ": one size per version");                                             \
    if (!s || version < 1 || version > TBLD__CURRENT(MACRO)) return TBLD_EINVAL;                       \
    static const tbld_##NAME d = TBLD_##MACRO##_INIT;                                                    \
    memcpy(s, &d, sizes[version - 1]);                                                                   \
    memcpy(s, &version, sizeof version); /* version is every struct's first field */                     \
    return TBLD_OK;                                                                                      \
  }
TBLD__STRUCTS(TBLD__INIT_FN)
