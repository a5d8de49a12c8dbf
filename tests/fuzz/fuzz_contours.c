/* Fuzz target: the plain-text contour format (tbld_contours_read() on *.txt). */
#include "fuzz.h"
#include "fuzz_contours.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_read_contours(data, size, "txt");
  return 0;
}
