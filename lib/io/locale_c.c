/* Thread-local switch to the "C" locale for number formatting and parsing. */
#include <pthread.h>

#include "locale_c.h"

static locale_t c_locale = (locale_t)0;
static pthread_once_t once = PTHREAD_ONCE_INIT;
static void make(void) { c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0); }

locale_t tbld__use_c_locale(void) {
  pthread_once(&once, make);
  return c_locale ? uselocale(c_locale) : (locale_t)0;
}

void tbld__restore_locale(locale_t old) {
  if (old) uselocale(old);
}
