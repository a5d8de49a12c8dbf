/* Public structs across library versions: options read, and reports written, at the caller's version only. */
#ifndef TBLD_CORE_VERSIONED_H
#define TBLD_CORE_VERSIONED_H

#include "internal.h"
#include "structs.h"

/* For each struct of the table (structs.h):
 *  tbld__take_NAME(ctx, in, out): *out = the current defaults, then the fields of in's version copied from in
 *    (in NULL: the defaults alone); out->version is the current one. TBLD_EINVAL (with a message) unless
 *    1 <= in->version <= current.
 *  tbld__check_NAME(ctx, s): TBLD_OK for s NULL or 1 <= s->version <= current; TBLD_EINVAL with a message else.
 *  tbld__give_NAME(s, full): copies into the caller's checked s (NULL: nothing) the fields of its version
 *    from full, keeping s->version. */
#define TBLD__VERSIONED_DECL(NAME, MACRO, ...)                                                             \
  int tbld__take_##NAME(tbld_context *ctx, const tbld_##NAME *in, tbld_##NAME *out);                     \
  int tbld__check_##NAME(tbld_context *ctx, const tbld_##NAME *s);                                       \
  void tbld__give_##NAME(tbld_##NAME *s, const tbld_##NAME *full);
TBLD__STRUCTS(TBLD__VERSIONED_DECL)

#endif /* TBLD_CORE_VERSIONED_H */
