/* libterrabld: error codes (values fixed forever) and their descriptions. */
#ifndef TERRABLD_ERRORS_H
#define TERRABLD_ERRORS_H

#include "common.h"

TBLD_BEGIN_DECLS

/** Return codes of every fallible call. Values never change; retired codes stay reserved. \since 0.1 */
enum {
  TBLD_OK = 0,               /**< success */
  TBLD_EINVAL = -1,          /**< an argument is invalid (NULL, out of range, NaN, ...) */
  TBLD_ENOMEM = -2,          /**< out of memory */
  TBLD_EIO = -3,             /**< a file could not be opened, read or written */
  TBLD_EFORMAT = -4,         /**< a file or data set is malformed */
  TBLD_EBUFS = -5,           /**< a caller buffer is too small */
  TBLD_EDEGENERATE = -6,     /**< geometry is degenerate (zero area, collinear, ...) */
  TBLD_ENONMANIFOLD = -7,    /**< a mesh is not a 2-manifold where one is required */
  TBLD_ECANCELED = -8,       /**< the progress callback asked to stop */
  TBLD_EUNSUPPORTED = -9,    /**< a feature or format is not supported (by this build) */
  TBLD_EINTERNAL = -10,      /**< a bug or an unexpected failure inside the library */
  TBLD_ESELFINTERSECT = -11  /**< a mesh or polygon intersects itself where that is not allowed */
};

/** A static English description of a code ("invalid argument", ...); never NULL, never free it. \since 0.1 */
TBLD_API const char *tbld_strerror(int code);

TBLD_END_DECLS

#endif /* TERRABLD_ERRORS_H */
