// Exact 2D tests on footprint rings: pairs of ring segments that cross or touch other than at the shared
// corner of consecutive segments (CGAL box intersection + Epick predicates).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <vector>

#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 P;
typedef CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT> Box;

struct found {};

}  // namespace

extern "C" int tbld_shim_rings_cross(tbld_context *ctx, const double *xy, const size_t *sizes, size_t nrings,
                                     tbld_shim_crossing *out) {
  return tbld_shim::guard(ctx, "ring intersection test", [&] {
    out->found = 0;
    std::vector<size_t> start(nrings + 1, 0), ring_of;
    for (size_t r = 0; r < nrings; ++r) start[r + 1] = start[r] + sizes[r];
    size_t n = start[nrings];
    ring_of.resize(n);
    std::vector<Box> boxes;
    boxes.reserve(n);
    auto p = [&](size_t i) { return P(xy[2 * i], xy[2 * i + 1]); };
    auto next = [&](size_t i) { size_t r = ring_of[i]; return i + 1 == start[r + 1] ? start[r] : i + 1; };
    for (size_t r = 0; r < nrings; ++r)
      for (size_t i = start[r]; i < start[r + 1]; ++i) ring_of[i] = r;
    for (size_t i = 0; i < n; ++i) {
      P a = p(i), b = p(next(i));
      double lo[2] = {std::min(a.x(), b.x()), std::min(a.y(), b.y())};
      double hi[2] = {std::max(a.x(), b.x()), std::max(a.y(), b.y())};
      boxes.push_back(Box(lo, hi, i));
    }
    auto report = [&](const Box &ba, const Box &bb) {
      size_t i = ba.handle(), j = bb.handle();
      K::Segment_2 s(p(i), p(next(i))), t(p(j), p(next(j)));
      bool adjacent = next(i) == j || next(j) == i;
      bool meet;
      if (adjacent) { // consecutive segments a-c, c-d share corner c: they must not fold back over it
        size_t c = next(i) == j ? j : i, a = c == j ? i : j, d = next(c);
        meet = CGAL::collinear(p(a), p(c), p(d)) && !CGAL::collinear_are_ordered_along_line(p(a), p(c), p(d));
      } else {
        meet = CGAL::do_intersect(s, t);
      }
      if (!meet) return;
      out->found = 1;
      out->ring[0] = ring_of[i], out->ring[1] = ring_of[j];
      out->seg[0] = i - start[ring_of[i]], out->seg[1] = j - start[ring_of[j]];
      auto x = CGAL::intersection(s, t);
      P w = p(next(i));
      if (x) {
        if (const P *q = boost::get<P>(&*x)) w = *q;
        else if (const K::Segment_2 *g = boost::get<K::Segment_2>(&*x)) w = g->source();
      }
      out->where[0] = w.x(), out->where[1] = w.y();
      throw found();
    };
    try {
      CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), report);
    } catch (const found &) {
    }
    return TBLD_OK;
  });
}
