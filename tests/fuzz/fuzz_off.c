/* Fuzz target: tbld_mesh_read() on any bytes as OFF, then the checks a user runs on what it read. */
#include "fuzz.h"
#include "fuzz_mesh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  fuzz_read_mesh(data, size, "off", TBLD_FORMAT_OFF);
  return 0;
}
