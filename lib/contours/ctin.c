/* The contour TIN container: its points (grown one at a time) and the arrays freed with it. */
#include <stdlib.h>

#include "ctin.h"

int tbld__ctin_add_point(tbld__ctin *T, double x, double y, double z, int32_t kind) {
  void **const p[] = {(void **)&T->xy, (void **)&T->z, (void **)&T->kind, (void **)&T->vreg};
  const size_t elem[] = {2 * sizeof(double), sizeof(double), sizeof(int32_t), sizeof(uint32_t)};
  if (!tbld__grow_arrays(&T->cap, T->np + 1, p, elem, 4)) return 0;
  T->xy[2 * T->np] = x, T->xy[2 * T->np + 1] = y, T->z[T->np] = z, T->kind[T->np] = kind;
  T->vreg[T->np] = UINT32_MAX;
  T->np++;
  return 1;
}

void tbld__ctin_free(tbld__ctin *T) {
  free(T->xy), free(T->z), free(T->kind), free(T->vreg);
  free(T->tri), free(T->nbr), free(T->cons);
  free(T->region), free(T->lo), free(T->hi), free(T->dir), free(T->dmax), free(T->border), free(T->bpos), free(T->multi);
}
