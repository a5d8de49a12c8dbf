/* Fuzz target: ASCII DXF contours (tbld_contours_read() on *.dxf). */
#include "fuzz.h"
#include "fuzz_contours.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_read_contours(data, size, "dxf");
  return 0;
}
