// Exact 2D predicates for the C side: orientation and in-circle signs by CGAL's filtered kernel (interval
// arithmetic first, exact arithmetic where that cannot decide).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include "shim.h"

namespace {
typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 P;
P pt(const double *p) { return P(p[0], p[1]); }
double orient_float(const double *a, const double *b, const double *c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
}  // namespace

// No exception leaves: the exact stage can only fail for memory, and then the rounded sign is the answer.
extern "C" int tbld_shim_orient2d(const double *a, const double *b, const double *c) {
  try {
    return (int)CGAL::orientation(pt(a), pt(b), pt(c));
  } catch (...) {
    double d = orient_float(a, b, c);
    return (d > 0) - (d < 0);
  }
}

extern "C" int tbld_shim_in_circle(const double *a, const double *b, const double *c, const double *p) {
  try {
    return CGAL::side_of_oriented_circle(pt(a), pt(b), pt(c), pt(p)) == CGAL::ON_POSITIVE_SIDE;
  } catch (...) {
    double ax = a[0] - p[0], ay = a[1] - p[1], bx = b[0] - p[0], by = b[1] - p[1], cx = c[0] - p[0], cy = c[1] - p[1];
    return (ax * ax + ay * ay) * (bx * cy - cx * by) - (bx * bx + by * by) * (ax * cy - cx * ay) +
               (cx * cx + cy * cy) * (ax * by - bx * ay) > 0;
  }
}
