// Exact mesh checks for tbld_mesh_check: degenerate faces, self-intersecting face pairs, T-junctions.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <cmath>
#include <vector>

#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 P;
typedef CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT> Box;

struct stop_counting {};

inline P pt(const double *xyz, uint32_t i) { return P(xyz[3 * (size_t)i], xyz[3 * (size_t)i + 1], xyz[3 * (size_t)i + 2]); }

// Two non-degenerate faces meet improperly? Follows the usual rule: faces sharing an edge must not fold
// onto each other; faces sharing a vertex must meet only there; other faces must not meet at all.
bool faces_meet(const double *xyz, const uint32_t *ta, const uint32_t *tb) {
  int sa[3] = {-1, -1, -1}, sb[3] = {-1, -1, -1}, shared = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (ta[i] == tb[j]) {
        sa[i] = j;
        sb[j] = i;
        ++shared;
      }
  P a[3] = {pt(xyz, ta[0]), pt(xyz, ta[1]), pt(xyz, ta[2])};
  P b[3] = {pt(xyz, tb[0]), pt(xyz, tb[1]), pt(xyz, tb[2])};
  // the cheap exit of almost every pair: one face strictly on one side of the other's plane, but for what they
  // share (their vertex, or nothing)
  if (shared < 2) {
    for (int side = 0; side < 2; ++side) {
      const P *u = side ? b : a, *w = side ? a : b;
      const int *sw = side ? sa : sb;
      int pos = 0, neg = 0;
      for (int k = 0; k < 3; ++k) {
        if (sw[k] >= 0) continue;
        CGAL::Orientation o = CGAL::orientation(u[0], u[1], u[2], w[k]);
        pos += o == CGAL::POSITIVE, neg += o == CGAL::NEGATIVE;
      }
      if ((pos == 3 - shared && !neg) || (neg == 3 - shared && !pos)) return false;
    }
  }
  if (shared == 0) return CGAL::do_intersect(K::Triangle_3(a[0], a[1], a[2]), K::Triangle_3(b[0], b[1], b[2]));
  if (shared == 1) {
    int ia = 0;
    while (sa[ia] < 0) ++ia;
    int ib = sa[ia];
    K::Segment_3 ea(a[(ia + 1) % 3], a[(ia + 2) % 3]), eb(b[(ib + 1) % 3], b[(ib + 2) % 3]);
    return CGAL::do_intersect(ea, K::Triangle_3(b[0], b[1], b[2])) ||
           CGAL::do_intersect(eb, K::Triangle_3(a[0], a[1], a[2]));
  }
  if (shared == 2) {
    int ia = 0;
    while (sa[ia] >= 0) ++ia;
    int ib = 0;
    while (sb[ib] >= 0) ++ib;
    const P &p = a[(ia + 1) % 3], &q = a[(ia + 2) % 3];
    // apexes on either side of the edge seen along the axis a's plane is least steep to: not folded (coplanar,
    // they would be on either side in the plane too), without the exact coplanarity test
    K::Vector_3 n = CGAL::cross_product(q - p, a[ia] - p);
    double nx = std::fabs(n.x()), ny = std::fabs(n.y()), nz = std::fabs(n.z());
    int drop = nz >= nx && nz >= ny ? 2 : ny >= nx ? 1 : 0;
    auto flat = [&](const P &u) { return K::Point_2(drop == 0 ? u.y() : u.x(), drop == 2 ? u.y() : u.z()); };
    CGAL::Orientation sr = CGAL::orientation(flat(p), flat(q), flat(a[ia])), ss = CGAL::orientation(flat(p), flat(q), flat(b[ib]));
    if (sr != CGAL::COLLINEAR && ss != CGAL::COLLINEAR && sr != ss) return false;
    return CGAL::coplanar(p, q, a[ia], b[ib]) && CGAL::coplanar_orientation(p, q, a[ia], b[ib]) == CGAL::POSITIVE;
  }
  return false;  // same three vertices: a duplicate face, counted by the topology pass
}

}  // namespace

extern "C" int tbld_shim_degenerate_faces(tbld_context *ctx, const double *xyz, const uint32_t *tri, size_t nt,
                                          uint8_t *deg) {
  return tbld_shim::guard(ctx, "degenerate face test", [&] {
    for (size_t f = 0; f < nt; ++f) {
      const uint32_t *t = tri + 3 * f;
      deg[f] = t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
               CGAL::collinear(pt(xyz, t[0]), pt(xyz, t[1]), pt(xyz, t[2]));
    }
    return TBLD_OK;
  });
}

extern "C" int tbld_shim_faces_meet(tbld_context *ctx, const double *xyz, const uint32_t *tri, const uint32_t *pairs,
                                    size_t n, uint8_t *meet) {
  return tbld_shim::guard(ctx, "self-intersection test", [&] {
    for (size_t k = 0; k < n; ++k)
      meet[k] = faces_meet(xyz, tri + 3 * (size_t)pairs[2 * k], tri + 3 * (size_t)pairs[2 * k + 1]);
    return TBLD_OK;
  });
}

extern "C" int tbld_shim_tjunctions(tbld_context *ctx, const double *xyz, const uint32_t *bverts, size_t nbv,
                                    const uint32_t *bedges, size_t nbe, uint64_t *count, uint32_t example[3]) {
  return tbld_shim::guard(ctx, "T-junction test", [&] {
    *count = 0;
    example[0] = example[1] = example[2] = UINT32_MAX;
    std::vector<Box> vb, eb;
    vb.reserve(nbv);
    eb.reserve(nbe);
    for (size_t i = 0; i < nbv; ++i) vb.push_back(Box(pt(xyz, bverts[i]).bbox(), i));
    for (size_t i = 0; i < nbe; ++i)
      eb.push_back(Box(pt(xyz, bedges[2 * i]).bbox() + pt(xyz, bedges[2 * i + 1]).bbox(), nbv + i));
    auto report = [&](const Box &v, const Box &e) {
      uint32_t vi = bverts[v.handle()];
      const uint32_t *ed = bedges + 2 * (e.handle() - nbv);
      if (vi == ed[0] || vi == ed[1]) return;
      P p = pt(xyz, vi), a = pt(xyz, ed[0]), b = pt(xyz, ed[1]);
      if (!CGAL::collinear(a, p, b) || !CGAL::collinear_are_strictly_ordered_along_line(a, p, b)) return;
      if (*count == 0 || vi < example[0]) {
        example[0] = vi;
        example[1] = ed[0];
        example[2] = ed[1];
      }
      ++*count;
    };
    CGAL::box_intersection_d(vb.begin(), vb.end(), eb.begin(), eb.end(), report);
    return TBLD_OK;
  });
}
