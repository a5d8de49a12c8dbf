/* libterrabld: compile-time and run-time version numbers. */
#ifndef TERRABLD_VERSION_H
#define TERRABLD_VERSION_H

#include "common.h"

/* CMake reads these three lines; keep their form. */
#define TBLD_VERSION_MAJOR 0
#define TBLD_VERSION_MINOR 1
#define TBLD_VERSION_PATCH 0

/** MAJOR*10000 + MINOR*100 + PATCH, e.g. 100 for 0.1.0. \since 0.1 */
#define TBLD_VERSION_NUMBER (TBLD_VERSION_MAJOR * 10000 + TBLD_VERSION_MINOR * 100 + TBLD_VERSION_PATCH)
#define TBLD_VERSION_STR_(x) #x
#define TBLD_VERSION_STR(x) TBLD_VERSION_STR_(x)
/** "MAJOR.MINOR.PATCH". \since 0.1 */
#define TBLD_VERSION_STRING \
  TBLD_VERSION_STR(TBLD_VERSION_MAJOR) "." TBLD_VERSION_STR(TBLD_VERSION_MINOR) "." TBLD_VERSION_STR(TBLD_VERSION_PATCH)
/** True when the headers are at least version MAJOR.MINOR.PATCH. \since 0.1 */
#define TBLD_AT_LEAST_VERSION(major, minor, patch) \
  (TBLD_VERSION_NUMBER >= ((major) * 10000 + (minor) * 100 + (patch)))

TBLD_BEGIN_DECLS

/** The version number of the library actually loaded (compare with TBLD_VERSION_NUMBER). \since 0.1 */
TBLD_API unsigned int tbld_version_number(void);
/** The loaded library's version as a static string; never free it. \since 0.1 */
TBLD_API const char *tbld_version_string(void);

TBLD_END_DECLS

#endif /* TERRABLD_VERSION_H */
