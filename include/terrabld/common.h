/* libterrabld: export macro, C linkage guards and the basic includes every public header needs. */
#ifndef TERRABLD_COMMON_H
#define TERRABLD_COMMON_H

#include <stddef.h>
#include <stdint.h>

#if defined(TBLD_STATIC)
#  define TBLD_API
#elif defined(_WIN32)
#  if defined(TBLD_BUILDING)
#    define TBLD_API __declspec(dllexport)
#  else
#    define TBLD_API __declspec(dllimport)
#  endif
#elif defined(__GNUC__) && __GNUC__ >= 4
#  define TBLD_API __attribute__((visibility("default")))
#else
#  define TBLD_API
#endif

#ifdef __cplusplus
#  define TBLD_BEGIN_DECLS extern "C" {
#  define TBLD_END_DECLS }
#else
#  define TBLD_BEGIN_DECLS
#  define TBLD_END_DECLS
#endif

/* The library's own ABI test builds a copy of it with TBLD_ABI_TEST_APPEND defined, which appends this field
 * to every versioned struct, as a later version of the library would, to check that a caller built against
 * this version still works with it (tests/abi). Never define it: it changes every struct. */
#ifdef TBLD_ABI_TEST_APPEND
#  define TBLD_ABI_TEST_FIELD double tbld_abi_test_appended;
#else
#  define TBLD_ABI_TEST_FIELD
#endif

#endif /* TERRABLD_COMMON_H */
