/* Internal: the library's one quickselect (Hoare partition about the middle element), made per element type. */
#ifndef TBLD_CORE_SELECT_H
#define TBLD_CORE_SELECT_H

#include <stddef.h>

/* Defines static void NAME(T *a, size_t n, size_t k, const void *user): reorders a[0..n) (n >= 1) so that a[k]
 * is the element of rank k by KEY(element, user), a double expression; smaller keys before it, larger after. */
#define TBLD__SELECT(NAME, T, KEY)                               \
  static void NAME(T *a, size_t n, size_t k, const void *user) { \
    (void)user;                                                  \
    size_t lo = 0, hi = n - 1;                                   \
    while (lo < hi) {                                            \
      double pivot = KEY(a[(lo + hi) / 2], user);                \
      size_t i = lo, j = hi;                                     \
      while (i <= j) {                                           \
        while (KEY(a[i], user) < pivot) i++;                     \
        while (KEY(a[j], user) > pivot) j--;                     \
        if (i <= j) {                                            \
          T t = a[i];                                            \
          a[i] = a[j], a[j] = t;                                 \
          i++;                                                   \
          if (j == 0) break;                                     \
          j--;                                                   \
        }                                                        \
      }                                                          \
      if (k <= j) hi = j;                                        \
      else if (k >= i) lo = i;                                   \
      else break;                                                \
    }                                                            \
  }

#endif /* TBLD_CORE_SELECT_H */
