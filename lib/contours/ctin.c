/* The contour TIN container: its points (grown one at a time) and the arrays freed with it. */
#include <stdlib.h>

#include "ctin.h"

int tbld__ctin_add_point(tbld__ctin *T, double x, double y, double z, int32_t kind) {
  if (T->np == T->cap) {
    size_t c = T->cap ? 2 * T->cap : 1024;
    double *xy = realloc(T->xy, 2 * c * sizeof(double));
    if (xy) T->xy = xy;
    double *zz = xy ? realloc(T->z, c * sizeof(double)) : NULL;
    if (zz) T->z = zz;
    int32_t *k = zz ? realloc(T->kind, c * sizeof(int32_t)) : NULL;
    if (k) T->kind = k;
    uint32_t *vr = k ? realloc(T->vreg, c * sizeof(uint32_t)) : NULL;
    if (!vr) return 0;
    T->vreg = vr, T->cap = c;
  }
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
