// The constrained triangulation a polygon of a polyset is meshed in (a TIN in plan for a height field): its
// types, 3D angles of its faces, and the passes that mend slivers (tin_slivers.cpp).
#ifndef TBLD_SHIM_TIN_CDT_HPP
#define TBLD_SHIM_TIN_CDT_HPP

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "shim.h"

namespace tbld_tin {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
struct vinfo {
  uint32_t id = UINT32_MAX; // the point's index; UINT32_MAX for a point the refinement added
  double z = 0;
};
struct finfo {
  int nesting = -1;
  double err = 0;                // greedy pass: the worst candidate in the face and its error
  uint32_t cand = UINT32_MAX;
  uint32_t head = UINT32_MAX;    // greedy pass: the candidates inside the face (a list through greedy::next)
};
typedef CGAL::Triangulation_vertex_base_with_info_2<vinfo, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<finfo, K> Fbi;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbi> Fbc;
typedef CGAL::Delaunay_mesh_face_base_2<K, Fbc> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag> CDT;
typedef CDT::Face_handle Face;
typedef CDT::Vertex_handle Vertex;
typedef K::Point_2 P2;

// A ray tracer's float tests miss needles: below this many degrees a face is a sliver (TBLD_SLIVER_DEG).
constexpr double SLIVER_DEG = 1.0;
// Plan faces at least this good are never refined for their angle in 3D: the Delaunay refinement then still
// terminates (its bound is 20.7 degrees); only a cliff steeper than about 87 degrees leaves slivers above it.
constexpr double PLAN_FLOOR_DEG = 20.0;

// The angle at a of triangle a b c, in degrees.
inline double corner_angle(const P2 &a, const P2 &b, const P2 &c) {
  double ux = b.x() - a.x(), uy = b.y() - a.y(), wx = c.x() - a.x(), wy = c.y() - a.y();
  return std::atan2(std::fabs(ux * wy - uy * wx), ux * wx + uy * wy) * 180.0 / M_PI;
}

inline double min_angle_deg(const P2 &a, const P2 &b, const P2 &c) {
  return std::min({corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)});
}

// A point of a face with its height (0 in a plane's own frame).
struct P3 {
  double x, y, z;
};
inline P3 lift(const Vertex &v) { return {v->point().x(), v->point().y(), v->info().z}; }

// Height at (x, y) of the plane through a, b, c; false when the triangle is degenerate in plan, or when (x, y)
// lies outside it (in plan) by more than slack in its barycentric coordinates (HUGE_VAL: anywhere).
inline bool plane_at(const P3 &a, const P3 &b, const P3 &c, double x, double y, double *z, double slack = 1e-12) {
  double bx = b.x - a.x, by = b.y - a.y, cx = c.x - a.x, cy = c.y - a.y, d = bx * cy - cx * by;
  if (d == 0) return false;
  double px = x - a.x, py = y - a.y, l1 = (px * cy - cx * py) / d, l2 = (bx * py - px * by) / d;
  if (l1 < -slack || l2 < -slack || l1 + l2 > 1 + slack) return false;
  *z = a.z + l1 * (b.z - a.z) + l2 * (c.z - a.z);
  return true;
}

// Height of the plane through face f's corners at (x, y) (its first corner's when f is degenerate in plan).
inline double plane_z(const Face &f, double x, double y) {
  P3 a = lift(f->vertex(0));
  double z = a.z;
  plane_at(a, lift(f->vertex(1)), lift(f->vertex(2)), x, y, &z, HUGE_VAL);
  return z;
}

// |(b - a) x (c - a)|, twice the area of triangle a b c; *dot: (b - a) . (c - a).
inline double twice_area3(const P3 &a, const P3 &b, const P3 &c, double *dot = nullptr) {
  double u[3] = {b.x - a.x, b.y - a.y, b.z - a.z}, w[3] = {c.x - a.x, c.y - a.y, c.z - a.z};
  double n[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
  if (dot) *dot = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  return std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
}

// The angle at a of triangle a b c in 3D, in degrees.
inline double corner_angle3(const P3 &a, const P3 &b, const P3 &c) {
  double dot, cross = twice_area3(a, b, c, &dot);
  return std::atan2(cross, dot) * 180.0 / M_PI;
}

// Face f's three corner angles in 3D (k: at vertex k).
inline void angles3(const Face &f, double ang[3]) {
  P3 p[3] = {lift(f->vertex(0)), lift(f->vertex(1)), lift(f->vertex(2))};
  for (int k = 0; k < 3; ++k) ang[k] = corner_angle3(p[k], p[CDT::ccw(k)], p[CDT::cw(k)]);
}

// The smallest corner angle of triangle a b c in 3D, in degrees.
inline double min3(const P3 &a, const P3 &b, const P3 &c) {
  return std::min({corner_angle3(a, b, c), corner_angle3(b, c, a), corner_angle3(c, a, b)});
}

// Whether triangle a b c has a corner below SLIVER_DEG in 3D, without trigonometry: the smallest corner faces
// the shortest edge, and its sine is twice the area over the product of the other two (no sliver when degenerate
// to a point).
inline bool below_sliver(const P3 &a, const P3 &b, const P3 &c) {
  const double s2 = 3.0458649045213493e-4; // sin^2(1 degree)
  static_assert(SLIVER_DEG == 1.0, "s2 is sin^2(SLIVER_DEG)");
  double ab = (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z);
  double bc = (c.x - b.x) * (c.x - b.x) + (c.y - b.y) * (c.y - b.y) + (c.z - b.z) * (c.z - b.z);
  double ca = (a.x - c.x) * (a.x - c.x) + (a.y - c.y) * (a.y - c.y) + (a.z - c.z) * (a.z - c.z);
  double t = twice_area3(a, b, c), l = std::min({ab, bc, ca});
  double others = l == ab ? bc * ca : l == bc ? ab * ca : ab * bc;
  return t * t < s2 * others;
}

// The corner of the smallest of three angles.
inline int smallest(const double a[3]) { return a[0] <= a[1] && a[0] <= a[2] ? 0 : a[1] <= a[2] ? 1 : 2; }

// Whether all three corners of face f are ring points (the first nring vertices), none added inside.
inline bool all_ring(const Face &f, size_t nring) {
  return f->vertex(0)->info().id < nring && f->vertex(1)->info().id < nring && f->vertex(2)->info().id < nring;
}

// 0: face f has no angle below SLIVER_DEG in 3D; 2: it has, forced by the input; 1: it has, though the input
// does not force it (tin_slivers.cpp says which inputs force one). floor: the polygon's split floor.
int sliver(const Face &f, size_t nring, double floor, bool tin);

// Removes inner vertex v, whose star was inside the polygon: so are the faces that fill it again (into *made
// when given).
void remove_inner(CDT &cdt, Vertex v, std::vector<Face> *made);

// The sliver passes of a height field's TIN, after its refinement (the ids of the refinement's points:
// UINT32_MAX - 1, their heights known): points where Mesh_2 would put none, then refinement points at a corner
// of a sliver removed, then edges flipped (the TIN is no longer Delaunay then).
void finish_slivers(CDT &cdt, const tbld_shim_pmesh_in *in, size_t nring);

}  // namespace tbld_tin

#endif
