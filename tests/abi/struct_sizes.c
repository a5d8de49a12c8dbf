/* Prints every versioned public struct as "name size version" (from the library's own table), for the Python
 * binding's test that its ctypes mirrors have the C sizes. */
#include <stdio.h>

#include "../../lib/core/structs.h"

#define TBLD__PRINT(NAME, MACRO, ...) printf("%s %zu %u\n", #NAME, sizeof(tbld_##NAME), (unsigned)TBLD_##MACRO##_VERSION);

int main(void) {
  TBLD__STRUCTS(TBLD__PRINT)
  return 0;
}
