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
#include <memory>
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

typedef std::pair<P, uint32_t> PI;
typedef CGAL::Spatial_sort_traits_adapter_2<K, CGAL::First_of_pair_property_map<PI>> Traits;
typedef CGAL::Hilbert_sort_2<Traits, CGAL::Hilbert_sort_median_policy, CGAL::Sequential_tag> Sort;

}  // namespace

// The points in CGAL's spatial_sort order (a fixed shuffle, then Hilbert sorts at growing scales: the first
// quarter recursively, the rest as one), inserted each with the last vertex's face as the hint.
struct tbld_shim_cdt {
  CDT cdt;
  std::vector<PI> pts;
  std::ptrdiff_t middle = 0; // the first quarter, then the rest
  std::vector<CDT::Vertex_handle> handles;
  CDT::Face_handle hint;

  void insert(std::ptrdiff_t from, std::ptrdiff_t to, uint32_t *kept) {
    for (auto q = pts.begin() + from; q != pts.begin() + to; ++q) {
      size_t before = cdt.number_of_vertices();
      CDT::Vertex_handle v = cdt.insert(q->first, hint);
      if (cdt.number_of_vertices() > before) v->info() = q->second;
      kept[q->second] = v->info();
      handles[q->second] = v;
      hint = v->face();
    }
  }
};

extern "C" int tbld_shim_cdt_begin(tbld_context *ctx, const double *xy, size_t npts, tbld_shim_cdt **out) {
  *out = NULL;
  return tbld_shim::guard(ctx, "contour triangulation", [&] {
    std::unique_ptr<tbld_shim_cdt> t(new tbld_shim_cdt);
    t->pts.resize(npts);
    t->handles.resize(npts);
    for (size_t i = 0; i < npts; ++i) t->pts[i] = PI(P(xy[2 * i], xy[2 * i + 1]), (uint32_t)i);
    boost::rand48 random; // as CGAL::spatial_sort shuffles (its default thresholds and ratio in the parts too)
    boost::random_number_generator<boost::rand48, std::ptrdiff_t> rng(random);
    CGAL::cpp98::random_shuffle(t->pts.begin(), t->pts.end(), rng);
    if (t->pts.size() >= 16) t->middle = std::ptrdiff_t(double(t->pts.size()) * 0.25);
    *out = t.release();
    return (int)TBLD_OK;
  });
}

extern "C" int tbld_shim_cdt_part(tbld_context *ctx, tbld_shim_cdt *t, int part, uint32_t *kept) {
  return tbld_shim::guard(ctx, "contour triangulation", [&] {
    Sort sort(Traits(), 4);
    if (part == 1) {
      sort(t->pts.begin() + t->middle, t->pts.end());
    } else {
      CGAL::Multiscale_sort<Sort>(sort, 16, 0.25)(t->pts.begin(), t->pts.begin() + t->middle);
      t->insert(0, t->middle, kept);
    }
    return (int)TBLD_OK;
  });
}

extern "C" int tbld_shim_cdt_finish(tbld_context *ctx, tbld_shim_cdt *t, const uint32_t *seg, size_t nseg,
                                    uint32_t *kept) {
  return tbld_shim::guard(ctx, "contour triangulation", [&] {
    t->insert(t->middle, (std::ptrdiff_t)t->pts.size(), kept);
    std::vector<PI>().swap(t->pts);
    try {
      for (size_t s = 0; s < nseg; ++s) {
        CDT::Vertex_handle a = t->handles[seg[2 * s]], b = t->handles[seg[2 * s + 1]];
        if (a != b) t->cdt.insert_constraint(a, b);
      }
    } catch (const CDT::Intersection_of_constraints_exception &) {
      return tbld__error(ctx, TBLD_ESELFINTERSECT, "contour triangulation: two constraints cross");
    }
    std::vector<CDT::Vertex_handle>().swap(t->handles);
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
