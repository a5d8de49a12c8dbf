/* Thread-local switch to the "C" locale so numbers are read and written with a '.' whatever the host's
 * LC_NUMERIC is. */
#ifndef TBLD_IO_LOCALE_C_H
#define TBLD_IO_LOCALE_C_H

#include <locale.h>

/* Makes the calling thread use the C locale; returns the previous one for tbld__restore_locale. */
locale_t tbld__use_c_locale(void);
void tbld__restore_locale(locale_t old);

#endif
