// A std::vector's items into a new malloc'd C array for a shim result (one extra slot, so never NULL when empty).
#ifndef TBLD_SHIM_COPY_OUT_HPP
#define TBLD_SHIM_COPY_OUT_HPP

#include <algorithm>
#include <new>
#include <vector>

#include "../core/internal.h"

namespace tbld_shim {

// Throws std::bad_alloc (turned into TBLD_ENOMEM by the firewall) when out of memory.
template <class T>
T *copy_out(const std::vector<T> &v) {
  T *p = (T *)tbld__malloc(v.size() + 1, sizeof(T));
  if (!p) throw std::bad_alloc();
  std::copy(v.begin(), v.end(), p);
  return p;
}

}  // namespace tbld_shim

#endif  // TBLD_SHIM_COPY_OUT_HPP
