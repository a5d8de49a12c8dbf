// The constrained Delaunay triangulation of contour lines (its faces are read once, then it is freed), and the exact
// search for the first pair of crossing segments that names them when the triangulation refuses a crossing.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <thread>
#include <vector>

#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_2 P;
typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<size_t, K> Fbi;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbi> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_requiring_constructions_tag>
    CDT;

struct crossing_found {};

// Inserts points in spatial order, each with the last vertex's face as the hint; kept[i] gets the index kept for
// point i (an earlier equal point's, or i) and handles[i] its vertex. The order is CGAL's spatial_sort (a fixed shuffle, then
// Hilbert sorts at growing scales: the first quarter recursively, the rest as one). With two threads the rest is
// sorted on the other one while the first quarter goes in: the same order, the same triangulation.
void insert_sorted(CDT &cdt, const double *xy, size_t n, uint32_t *kept, std::vector<CDT::Vertex_handle> &handles,
                   bool parallel) {
  typedef std::pair<P, uint32_t> PI;
  typedef CGAL::Spatial_sort_traits_adapter_2<K, CGAL::First_of_pair_property_map<PI>> Traits;
  typedef CGAL::Hilbert_sort_2<Traits, CGAL::Hilbert_sort_median_policy, CGAL::Sequential_tag> Sort;
  std::vector<PI> pts(n);
  for (size_t i = 0; i < n; ++i) pts[i] = PI(P(xy[2 * i], xy[2 * i + 1]), (uint32_t)i);
  boost::rand48 random; // as CGAL::spatial_sort shuffles (its default thresholds and ratio below too)
  boost::random_number_generator<boost::rand48, std::ptrdiff_t> rng(random);
  CGAL::cpp98::random_shuffle(pts.begin(), pts.end(), rng);
  Sort sort(Traits(), 4);
  auto middle = pts.begin();
  if (pts.size() >= 16) middle = pts.begin() + std::ptrdiff_t(double(pts.size()) * 0.25);
  std::thread helper;
  if (parallel && pts.end() - middle > 4096) helper = std::thread([&] { sort(middle, pts.end()); });
  else sort(middle, pts.end());
  struct joiner { // the helper is joined on every way out, exceptions included
    std::thread &t;
    ~joiner() { if (t.joinable()) t.join(); }
  } join_helper{helper};
  CGAL::Multiscale_sort<Sort>(sort, 16, 0.25)(pts.begin(), middle);
  CDT::Face_handle hint;
  for (auto q = pts.begin(); q != pts.end(); ++q) {
    if (q == middle && helper.joinable()) helper.join();
    size_t before = cdt.number_of_vertices();
    CDT::Vertex_handle v = cdt.insert(q->first, hint);
    if (cdt.number_of_vertices() > before) v->info() = q->second;
    kept[q->second] = v->info();
    handles[q->second] = v;
    hint = v->face();
  }
}

}  // namespace

struct tbld_shim_cdt {
  CDT cdt;
};

extern "C" int tbld_shim_cdt_build(tbld_context *ctx, int two_threads, const double *xy, size_t npts, const uint32_t *seg,
                                   size_t nseg, uint32_t *kept, tbld_shim_cdt **out) {
  *out = NULL;
  return tbld_shim::guard(ctx, "contour triangulation", [&] {
    tbld_shim_cdt *t = new tbld_shim_cdt;
    try {
      std::vector<CDT::Vertex_handle> h(npts);
      insert_sorted(t->cdt, xy, npts, kept, h, two_threads != 0);
      for (size_t s = 0; s < nseg; ++s) {
        CDT::Vertex_handle a = h[seg[2 * s]], b = h[seg[2 * s + 1]];
        if (a != b) t->cdt.insert_constraint(a, b);
      }
    } catch (const CDT::Intersection_of_constraints_exception &) {
      delete t;
      return tbld__error(ctx, TBLD_ESELFINTERSECT, "contour triangulation: two constraints cross");
    } catch (...) {
      delete t;
      throw;
    }
    *out = t;
    return (int)TBLD_OK;
  });
}

extern "C" int tbld_shim_cdt_faces(tbld_context *ctx, tbld_shim_cdt *t, tbld_shim_cdt_faces_out *out) {
  out->tri = NULL, out->nbr = NULL, out->cons = NULL, out->nt = 0;
  return tbld_shim::guard(ctx, "contour triangulation", [&] {
    CDT &cdt = t->cdt;
    size_t nt = cdt.number_of_faces(), i = 0;
    out->tri = (uint32_t *)tbld__malloc(3 * (nt ? nt : 1), sizeof(uint32_t));
    if (!out->tri) throw std::bad_alloc();
    out->nbr = (int64_t *)tbld__malloc(3 * (nt ? nt : 1), sizeof(int64_t));
    out->cons = (uint8_t *)tbld__malloc(nt ? nt : 1, 1);
    if (!out->nbr || !out->cons) throw std::bad_alloc();
    for (CDT::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f) f->info() = i++;
    i = 0;
    for (CDT::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f, ++i) {
      uint8_t c = 0;
      for (int k = 0; k < 3; ++k) {
        out->tri[3 * i + k] = f->vertex(k)->info();
        CDT::Face_handle g = f->neighbor(k);
        out->nbr[3 * i + k] = cdt.is_infinite(g) ? -1 : (int64_t)g->info();
        if (f->is_constrained(k)) c |= (uint8_t)(1u << k);
      }
      out->cons[i] = c;
    }
    out->nt = i;
    return (int)TBLD_OK;
  });
}

extern "C" void tbld_shim_cdt_free(tbld_shim_cdt *t) { delete t; }

extern "C" void tbld_shim_cdt_faces_free(tbld_shim_cdt_faces_out *o) {
  free(o->tri), free(o->nbr), free(o->cons);
  o->tri = NULL, o->nbr = NULL, o->cons = NULL, o->nt = 0;
}

extern "C" int tbld_shim_segments_cross(tbld_context *ctx, const double *xy, const uint32_t *seg, size_t nseg,
                                        size_t found[2], double where[2]) {
  return tbld_shim::guard(ctx, "contour crossing test", [&] {
    typedef CGAL::Box_intersection_d::Box_with_handle_d<double, 2, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT>
        Box;
    std::vector<Box> boxes;
    boxes.reserve(nseg);
    auto p = [&](uint32_t i) { return P(xy[2 * i], xy[2 * i + 1]); };
    for (size_t s = 0; s < nseg; ++s) {
      P a = p(seg[2 * s]), b = p(seg[2 * s + 1]);
      double lo[2] = {std::min(a.x(), b.x()), std::min(a.y(), b.y())};
      double hi[2] = {std::max(a.x(), b.x()), std::max(a.y(), b.y())};
      boxes.push_back(Box(lo, hi, s));
    }
    found[0] = found[1] = (size_t)-1;
    auto test = [&](const Box &x, const Box &y) {
      size_t s = x.handle(), u = y.handle();
      uint32_t a = seg[2 * s], b = seg[2 * s + 1], c = seg[2 * u], d = seg[2 * u + 1];
      K::Segment_2 S(p(a), p(b)), U(p(c), p(d));
      int shared = (a == c) + (a == d) + (b == c) + (b == d);
      if (shared >= 2) return;
      if (shared == 1) { /* meeting at the common end is fine; anything more is an overlap */
        uint32_t o1 = (a == c || a == d) ? b : a, o2 = (c == a || c == b) ? d : c;
        if (!U.has_on(p(o1)) && !S.has_on(p(o2))) return;
      } else if (!CGAL::do_intersect(S, U)) {
        return;
      }
      found[0] = std::min(s, u), found[1] = std::max(s, u);
      auto r = CGAL::intersection(S, U);
      P w = S.source();
      if (r) {
        if (const P *q = boost::get<P>(&*r)) w = *q;
        else if (const K::Segment_2 *g = boost::get<K::Segment_2>(&*r)) w = g->source();
      }
      where[0] = w.x(), where[1] = w.y();
      throw crossing_found();
    };
    try {
      CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), test);
    } catch (const crossing_found &) {
    }
    return TBLD_OK;
  });
}
