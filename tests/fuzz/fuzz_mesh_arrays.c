/* Fuzz target: tbld_mesh_new() on arrays drawn from the input (indices out of range, NaN, repeated vertices,
 * folds), then the checks a user runs on the mesh. */
#include "fuzz.h"
#include "fuzz_mesh.h"

#define MAX_VERTS 40
#define MAX_TRIS 60

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  tbld_context *ctx = fuzz_ctx();
  fuzz_cursor c = {data, size};
  size_t nv = fuzz_byte(&c) % (MAX_VERTS + 1), nt = fuzz_byte(&c) % (MAX_TRIS + 1);
  unsigned flags = fuzz_byte(&c);
  double xyz[3 * MAX_VERTS];
  uint32_t tris[3 * MAX_TRIS];
  uint8_t labels[MAX_TRIS];
  int32_t objects[MAX_TRIS];
  for (size_t i = 0; i < 3 * nv; i++) xyz[i] = fuzz_coord(&c);
  for (size_t i = 0; i < 3 * nt; i++) {
    unsigned b = fuzz_byte(&c);
    tris[i] = b == 0xff ? UINT32_MAX : (uint32_t)(b % (nv + 2)); /* now and then out of range */
  }
  for (size_t i = 0; i < nt; i++) {
    labels[i] = (uint8_t)fuzz_byte(&c);
    objects[i] = (int32_t)fuzz_byte(&c) - 2;
  }
  tbld_mesh *m = NULL;
  int rc = tbld_mesh_new(ctx, xyz, nv, tris, nt, (flags & 1) ? labels : NULL, (flags & 2) ? objects : NULL, &m);
  fuzz_expect_message(ctx, rc);
  if (rc == TBLD_OK) fuzz_use_mesh(ctx, m);
  tbld_mesh_free(m);
  return 0;
}
