// One polygon of a polyset meshed by CGAL: constrained Delaunay of its rings, greedy insertion of candidates
// for a height field (a vertical bound checked at the points and where input edges cross the TIN's edges),
// then optional Delaunay refinement (Mesh_2) for a minimum angle, a longest edge and a largest area, and on a
// height field the sliver passes of tin_slivers.cpp.
#include <CGAL/Delaunay_mesher_no_edge_refinement_2.h>
#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "copy_out.hpp"
#include "firewall.hpp"
#include "nesting.hpp"
#include "shim.h"
#include "tin_cdt.hpp"

using namespace tbld_tin;

namespace {

// A height field's point the refinement added takes its height on the TIN as it was before (tin), located from
// *hint when given (and left there); UINT32_MAX - 1 then marks it new with its height known.
void give_height(const CDT &tin, const Vertex &v, Face *hint = nullptr) {
  if (v->info().id != UINT32_MAX) return;
  Face f = tin.locate(v->point(), hint ? *hint : Face());
  if (hint) *hint = f;
  v->info().z = tin.is_infinite(f) ? 0 : plane_z(f, v->point().x(), v->point().y());
  v->info().id = UINT32_MAX - 1;
}

// Shape (sin^2 of the smallest angle), longest edge and area criteria for Mesh_2; on a height field (tin set)
// a face is bad too when it is a sliver in 3D while its plan angles are below PLAN_FLOOR_DEG (a steep slope).
// A face with an edge shorter than min_edge is never bad for its shape (inner points alone cannot mend the
// corner of a small input angle: they would crowd into it without end).
class criteria : public CGAL::Delaunay_mesh_criteria_2<CDT> {
  double edge2_, area_, min2_;
  const CDT *tin_;

 public:
  typedef CGAL::Delaunay_mesh_criteria_2<CDT> Base;
  typedef Base::Quality Quality;
  criteria(double sin2, double max_edge, double max_area, double min_edge, const CDT *tin)
      : Base(sin2), edge2_(max_edge * max_edge), area_(max_area), min2_(min_edge * min_edge), tin_(tin) {}
  class Is_bad : public Base::Is_bad {
    double edge2_, area_, min2_;
    const CDT *tin_;

   public:
    Is_bad(double b, double e2, double a, double m2, const CDT *tin, const K &k)
        : Base::Is_bad(b, k), edge2_(e2), area_(a), min2_(m2), tin_(tin) {}
    CGAL::Mesh_2::Face_badness operator()(const Quality q) const { return Base::Is_bad::operator()(q); }
    CGAL::Mesh_2::Face_badness operator()(const Face &f, Quality &q) const {
      const P2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
      double l2[3] = {CGAL::squared_distance(a, b), CGAL::squared_distance(b, c), CGAL::squared_distance(c, a)};
      double l = std::max({l2[0], l2[1], l2[2]}), s = std::min({l2[0], l2[1], l2[2]});
      if ((edge2_ > 0 && l > edge2_) || (area_ > 0 && std::fabs(CGAL::area(a, b, c)) > area_)) {
        q = Quality(1);
        return CGAL::Mesh_2::IMPERATIVELY_BAD;
      }
      CGAL::Mesh_2::Face_badness r = Base::Is_bad::operator()(f, q);
      if (r == CGAL::Mesh_2::NOT_BAD && tin_ && min_angle_deg(a, b, c) < PLAN_FLOOR_DEG) {
        double ang[3];
        for (int k = 0; k < 3; ++k) give_height(*tin_, f->vertex(k));
        angles3(f, ang);
        double m = std::min({ang[0], ang[1], ang[2]});
        if (m < SLIVER_DEG) q = Quality(std::sin(m * M_PI / 180.0) * std::sin(m * M_PI / 180.0)), r = CGAL::Mesh_2::BAD;
      }
      return r == CGAL::Mesh_2::BAD && s < min2_ ? CGAL::Mesh_2::NOT_BAD : r;
    }
  };
  Is_bad is_bad_object() const { return Is_bad(this->bound(), edge2_, area_, min2_, tin_, this->traits); }
};

// Refines cdt by Mesh_2 with inner points only (the rings' edges are shared: the caller splits them, on both
// sides) up to max_steiner points; true when that stopped it.
// Points the refinement put within rounding of a ring edge (a circumcentre on it, say) would leave caps there
// that the lift into 3D flattens or folds: they go again, and the faces refilling each one's star are marked
// inside the domain. Returns how many.
size_t drop_caps(CDT &cdt) {
  std::vector<Vertex> bad;
  for (Vertex v : cdt.finite_vertex_handles()) {
    if (v->info().id < UINT32_MAX - 1) continue; // only the refinement's points
    CDT::Face_circulator fc = cdt.incident_faces(v), done = fc;
    bool near = false;
    do {
      int i = fc->index(v);
      if (cdt.is_infinite(fc)) continue;
      const P2 &a = fc->vertex(CDT::ccw(i))->point(), &b = fc->vertex(CDT::cw(i))->point();
      double len2 = CGAL::squared_distance(a, b), ar = CGAL::area(a, b, v->point());
      // nearer a ring edge than a millionth of its length, or as near one of its ends (which the lift to 3D
      // can round onto the very same point)
      near = (fc->is_constrained(i) && 4 * ar * ar < 1e-12 * len2 * len2) ||
             std::min(CGAL::squared_distance(a, v->point()), CGAL::squared_distance(b, v->point())) < 1e-12 * len2;
    } while (!near && ++fc != done);
    if (near) bad.push_back(v);
  }
  for (Vertex v : bad) remove_inner(cdt, v, nullptr);
  return bad.size();
}

bool refine(CDT &cdt, const criteria &crit, size_t max_steiner) {
  CGAL::Delaunay_mesher_no_edge_refinement_2<CDT, criteria> mesher(cdt, crit);
  mesher.init(true);
  size_t steps = 0;
  while (steps < max_steiner && mesher.step_by_step_refine_mesh()) ++steps;
  return steps >= max_steiner && !mesher.is_refinement_done();
}

// Point i of a vector, for spatial sorting of indices.
struct point_map {
  const std::vector<P2> *v;
  typedef uint32_t key_type;
  typedef P2 value_type;
  typedef const P2 &reference;
  typedef boost::readable_property_map_tag category;
  friend reference get(const point_map &m, uint32_t i) { return (*m.v)[i]; }
};

struct greedy {
  const tbld_shim_pmesh_in *in;
  size_t nring;
  CDT &cdt;
  std::vector<Vertex> vh; // per point, once in the triangulation
  std::vector<Face> loc;  // per point not in it: the face holding it (last pass)
  std::vector<double> err;
  double max_err = 0;
  size_t inserted = 0;
  std::vector<uint32_t> keep_req = {}; // dropped contour points the TIN needs: to keep on their chains

  P2 pt(uint32_t i) const { return P2(in->xy[2 * i], in->xy[2 * i + 1]); }

  // Where the TIN changed since the input edges were last checked: a coarse grid over the points (all of it
  // at the start of a run), so the edges found within tol are checked again only there.
  static const int GN = 256;
  double gx0 = 0, gy0 = 0, gcell = 1;
  std::vector<uint8_t> dirty = {};
  bool all_dirty = true;

  void dirty_init() {
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < in->npts; ++i)
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], in->xy[2 * i + a]), hi[a] = std::max(hi[a], in->xy[2 * i + a]);
    gx0 = lo[0], gy0 = lo[1], gcell = std::max(std::max(hi[0] - lo[0], hi[1] - lo[1]) / GN, 1e-300);
    dirty.assign(GN * GN, 0);
    all_dirty = true;
  }
  int cell(double v, double v0) const {
    double c = std::floor((v - v0) / gcell);
    return c < 0 ? 0 : c >= GN ? GN - 1 : (int)c;
  }
  // Marks (touch = 0) or tests (touch = 1) the cells under a rectangle.
  bool cells(const double *b, bool touch) {
    if (all_dirty) return true;
    for (int j = cell(b[1], gy0); j <= cell(b[3], gy0); ++j)
      for (int i = cell(b[0], gx0); i <= cell(b[2], gx0); ++i) {
        if (touch && dirty[j * GN + i]) return true;
        if (!touch) dirty[j * GN + i] = 1;
      }
    return false;
  }
  static void grow(double *b, const P2 &p) {
    b[0] = std::min(b[0], p.x()), b[1] = std::min(b[1], p.y()), b[2] = std::max(b[2], p.x()), b[3] = std::max(b[3], p.y());
  }

  void insert(uint32_t c) {
    CDT::Locate_type lt;
    int li;
    Face f = cdt.locate(pt(c), lt, li, loc[c]);
    // on a ring (a constraint) the point would split it where the neighbour does not: leave it out
    if (lt == CDT::EDGE && cdt.is_constrained(CDT::Edge(f, li))) return;
    if (lt == CDT::VERTEX) {
      vh[c] = f->vertex(li);
      return;
    }
    if (cdt.is_infinite(f) || !f->is_in_domain()) return; // cut off by a simplified chain
    Vertex v = cdt.insert(pt(c), lt, f, li);
    v->info().id = c, v->info().z = in->z[c];
    vh[c] = v;
    ++inserted;
    CDT::Face_circulator fc = cdt.incident_faces(v), done(fc); // the star of v is in the polygon
    do fc->set_in_domain(true); while (++fc != done);
  }

  // The error of the TIN along input edge a-b (where it crosses the TIN's edges), inside the polygon.
  double along(uint32_t a, uint32_t b) {
    P2 p = pt(a), q = pt(b);
    if (p == q) return 0;
    Face start = vh[a] != Vertex() ? vh[a]->face() : loc[a];
    if (vh[a] == Vertex() && vh[b] == Vertex() && loc[a] == loc[b]) return 0;
    CDT::Line_face_circulator lfc = cdt.line_walk(p, q, start), done(lfc);
    if (lfc == nullptr) return 0;
    double worst = 0, za = in->z[a], zb = in->z[b], dx = q.x() - p.x(), dy = q.y() - p.y();
    for (int steps = 0; steps < 1000000; ++steps, ++lfc) {
      Face f = lfc;
      if (cdt.is_infinite(f)) break;
      bool has_q = true;
      for (int i = 0; i < 3; ++i) {
        const P2 &u = f->vertex(CDT::ccw(i))->point(), &w = f->vertex(CDT::cw(i))->point();
        if (CGAL::orientation(u, w, q) == CGAL::RIGHT_TURN) has_q = false;
        // on a ring edge (the border, a simplified chain) the vertical gap says little on a steep slope: the
        // chain has its own bound; inside, where segment p + t (q - p) meets edge u-w
        if (!f->is_in_domain() || (f->is_constrained(i) && f->vertex(CDT::ccw(i))->info().id < nring &&
                                   f->vertex(CDT::cw(i))->info().id < nring))
          continue;
        double ex = w.x() - u.x(), ey = w.y() - u.y(), den = dx * ey - dy * ex;
        if (den == 0) continue;
        double rx = u.x() - p.x(), ry = u.y() - p.y();
        double t = (rx * ey - ry * ex) / den, s = (rx * dy - ry * dx) / den;
        if (t < 0 || t > 1 || s < 0 || s > 1) continue;
        double e = std::fabs(za + t * (zb - za) - plane_z(f, p.x() + t * dx, p.y() + t * dy));
        worst = std::max(worst, e);
      }
      if (has_q || ++lfc == done) break;
      --lfc;
    }
    return worst;
  }

  struct forced {
    uint32_t a, b;
    double err;
  };

  // Makes input edge a-b (both ends in the TIN) an edge of it, as a constraint, when the segment stays inside
  // the polygon and meets no constraint and no other vertex; false when it cannot.
  // 1: the edge a-b made; 2: it was there already; 0: it cannot be made.
  int force(uint32_t a, uint32_t b) {
    Vertex va = vh[a], vb = vh[b];
    if (va == vb) return 0;
    Face f0;
    int i0;
    if (cdt.is_edge(va, vb, f0, i0)) return 2;
    const P2 &p = va->point(), &q = vb->point();
    CDT::Line_face_circulator lfc = cdt.line_walk(p, q, va->face()), done(lfc);
    if (lfc == nullptr) return 0;
    double box[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}; // the faces the new edge will remake
    for (int steps = 0; steps < 100000; ++steps) {
      Face f = lfc;
      if (cdt.is_infinite(f) || !f->is_in_domain()) return 0;
      for (int i = 0; i < 3; ++i) grow(box, f->vertex(i)->point());
      bool has_q = false;
      for (int i = 0; i < 3; ++i) {
        Vertex w = f->vertex(i);
        if (w == vb) has_q = true;
        if (w != va && w != vb && CGAL::collinear(p, q, w->point()) && CGAL::collinear_are_strictly_ordered_along_line(p, w->point(), q))
          return 0;
        const P2 &u = f->vertex(CDT::ccw(i))->point(), &x = f->vertex(CDT::cw(i))->point();
        if (f->is_constrained(i) && CGAL::do_intersect(K::Segment_2(p, q), K::Segment_2(u, x)) &&
            f->vertex(CDT::ccw(i)) != va && f->vertex(CDT::cw(i)) != va && f->vertex(CDT::ccw(i)) != vb &&
            f->vertex(CDT::cw(i)) != vb)
          return 0;
      }
      if (has_q || ++lfc == done) break;
    }
    cells(box, false);
    cdt.insert_constraint(va, vb);
    if (!cdt.is_edge(va, vb, f0, i0)) return 0;
    // the faces made again around the new edge are inside the polygon: mark them, up to the old ones
    std::vector<Face> stack{f0, f0->neighbor(i0)};
    while (!stack.empty()) {
      Face f = stack.back();
      stack.pop_back();
      if (cdt.is_infinite(f)) continue;
      f->set_in_domain(true);
      for (int i = 0; i < 3; ++i)
        if (!f->is_constrained(i) && !f->neighbor(i)->is_in_domain() && !cdt.is_infinite(f->neighbor(i)))
          stack.push_back(f->neighbor(i));
    }
    return 1;
  }

  std::vector<uint32_t> next = {}; // the candidate lists of the faces

  // Puts candidate c (not in the TIN) into the face holding it, found from hint; its error and the face's worst.
  void place(uint32_t c, Face hint) {
    if (vh[c] != Vertex()) return;
    Face f = loc[c] = cdt.locate(pt(c), hint);
    err[c] = 0;
    if (cdt.is_infinite(f)) return;
    next[c] = f->info().head, f->info().head = c;
    if (!f->is_in_domain()) return;
    double e = err[c] = std::fabs(in->z[c] - plane_z(f, in->xy[2 * c], in->xy[2 * c + 1]));
    if (e > in->tol && e > f->info().err) f->info().err = e, f->info().cand = c;
  }

  // Every candidate located again (at the start, and after the TIN changed other than by insertions).
  void place_all(const std::vector<uint32_t> &order) {
    for (Face f : cdt.all_face_handles()) f->info().err = 0, f->info().cand = UINT32_MAX, f->info().head = UINT32_MAX;
    Face hint;
    for (uint32_t c : order)
      if (vh[c] == Vertex()) place(c, hint), hint = loc[c];
  }

  // Inserts candidate c; the candidates of the faces it destroys go into the new ones (the conflict zone).
  void insert_and_move(uint32_t c, std::vector<Face> &conf, std::vector<uint32_t> &moved) {
    conf.clear(), moved.clear();
    CDT::Locate_type lt;
    int li;
    Face f = cdt.locate(pt(c), lt, li, loc[c]);
    bool plain = !cdt.is_infinite(f) && f->is_in_domain() && lt != CDT::VERTEX &&
                 !(lt == CDT::EDGE && cdt.is_constrained(CDT::Edge(f, li)));
    // a contour point the chains dropped goes back on its chain, for both sides (the caller keeps it and meshes
    // again): inside, it would lie within rounding of a ring edge, a needle there
    bool keep = plain && in->keep_requests && c >= nring + in->ncand;
    if (keep) keep_req.push_back(c);
    if (!plain || keep) { // left out (a vertex there, on a ring, outside, kept): never again; its face's worst anew
      if (!keep) insert(c);
      if (vh[c] == Vertex()) vh[c] = cdt.infinite_vertex();
      if (cdt.is_infinite(loc[c])) return;
      Face g = loc[c];
      uint32_t list = g->info().head;
      g->info().err = 0, g->info().cand = UINT32_MAX, g->info().head = UINT32_MAX;
      for (uint32_t k = list, n; k != UINT32_MAX; k = n) {
        n = next[k];
        if (vh[k] != Vertex()) continue;
        next[k] = g->info().head, g->info().head = k;
        if (g->is_in_domain() && err[k] > in->tol && err[k] > g->info().err) g->info().err = err[k], g->info().cand = k;
      }
      return;
    }
    // the faces of the conflict zone go (CGAL reuses some of their records for the new faces: cleared first)
    cdt.get_conflicts(pt(c), std::back_inserter(conf), f);
    for (Face g : conf) {
      for (uint32_t k = g->info().head; k != UINT32_MAX; k = next[k])
        if (k != c && vh[k] == Vertex()) moved.push_back(k);
      g->info().err = 0, g->info().cand = UINT32_MAX, g->info().head = UINT32_MAX;
    }
    insert(c);
    double box[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}; // the new faces: where the TIN changed
    CDT::Face_circulator fc = cdt.incident_faces(vh[c]), done(fc);
    do
      for (int i = 0; i < 3; ++i)
        if (!cdt.is_infinite(fc->vertex(i))) grow(box, fc->vertex(i)->point());
    while (++fc != done);
    cells(box, false);
    Face hint = vh[c]->face();
    for (uint32_t k : moved) place(k, hint), hint = loc[k];
  }

  void run() {
    std::vector<P2> pts;
    for (size_t i = 0; i < in->npts; ++i) pts.push_back(pt((uint32_t)i));
    typedef CGAL::Spatial_sort_traits_adapter_2<K, point_map> sort_traits;
    std::vector<uint32_t> active;
    for (size_t c = nring; c < in->npts; ++c) active.push_back((uint32_t)c); // the dropped contour points too
    CGAL::spatial_sort(active.begin(), active.end(),
                       sort_traits(point_map{&pts}));
    next.assign(in->npts, UINT32_MAX);
    dirty_init();
    std::vector<uint8_t> ok(3 * in->nin, 0); // input edges found within tol at the last check
    std::vector<forced> edges;
    std::vector<Face> conf;
    std::vector<uint32_t> moved;
    bool stale = true; // the lists must be built again
    for (;;) {
      if (stale) {
        size_t keep = 0;
        for (uint32_t c : active)
          if (vh[c] == Vertex()) active[keep++] = c;
        active.resize(keep);
        place_all(active);
        stale = false;
      }
      // close to one-at-a-time greedy, in batches: the faces' worst points within a factor of the worst of all
      double worst = 0, factor = 0.3;
      std::vector<std::pair<double, uint32_t>> cands; // one pass over the faces, then over their candidates
      for (Face f : cdt.finite_face_handles())
        if (f->info().cand != UINT32_MAX) cands.emplace_back(f->info().err, f->info().cand), worst = std::max(worst, f->info().err);
      std::vector<uint32_t> pick;
      for (const auto &c : cands)
        if (c.first >= factor * worst) pick.push_back(c.second);
      bool by_edges = pick.empty();
      if (by_edges) { // the points are within tol: now where input edges cross the TIN's edges
        std::vector<char> picked(in->npts, 0);
        max_err = 0;
        for (uint32_t c : active)
          if (vh[c] == Vertex()) max_err = std::max(max_err, err[c]);
        for (size_t t = 0; t < in->nin; ++t)
          for (int k = 0; k < 3; ++k) {
            uint32_t a = in->in_tris[3 * t + k], b = in->in_tris[3 * t + (k + 1) % 3], o = in->in_tris[3 * t + (k + 2) % 3];
            double eb[4] = {std::min(in->xy[2 * a], in->xy[2 * b]), std::min(in->xy[2 * a + 1], in->xy[2 * b + 1]),
                            std::max(in->xy[2 * a], in->xy[2 * b]), std::max(in->xy[2 * a + 1], in->xy[2 * b + 1])};
            if (ok[3 * t + k] && !cells(eb, true)) continue; // nothing changed near it since
            double e = along(a, b);
            ok[3 * t + k] = e <= in->tol;
            if (e <= in->tol) continue;
            // the endpoint (else the opposite corner) still out of the TIN, worse first; a dropped contour point
            // last, as it lies on a ring edge within rounding and would make a needle there
            uint32_t c = UINT32_MAX;
            for (int pass = 0; pass < 2 && c == UINT32_MAX; ++pass) {
              auto cand = [&](uint32_t x) {
                return x >= nring && vh[x] == Vertex() && (pass == 1 || x < nring + in->ncand);
              };
              if (cand(a) && (!cand(b) || err[a] >= err[b])) c = a;
              else if (cand(b)) c = b;
              else if (cand(o)) c = o;
            }
            if (c != UINT32_MAX) {
              if (!picked[c]) picked[c] = 1, pick.push_back(c);
            } else if (vh[a] != Vertex() && vh[b] != Vertex() && vh[a] != cdt.infinite_vertex() &&
                       vh[b] != cdt.infinite_vertex()) {
              edges.push_back({a, b, e}); // all corners in: the TIN took the other diagonal, take this one
            } else max_err = std::max(max_err, e); // left: reported
          }
        std::fill(dirty.begin(), dirty.end(), 0), all_dirty = false;
        if (pick.empty() && edges.empty()) break;
      }
      CGAL::spatial_sort(pick.begin(), pick.end(),
                         sort_traits(point_map{&pts}));
      for (uint32_t c : pick) insert_and_move(c, conf, moved);
      size_t made = 0;
      for (const forced &e : edges) {
        int r = force(e.a, e.b);
        if (r == 1) ++made;
        else max_err = std::max(max_err, along(e.a, e.b)); // not made, or there already: what is left, measured anew
                                                            // (the edges made before it may have mended it)
      }
      if (!edges.empty()) stale = true; // constraints remake faces outside any conflict zone
      edges.clear();
      if (pick.empty() && !made) break; // nothing changed: the same edges would come back for ever
    }
  }
};

// The ring edges (by their first point) that cross or touch another ring edge other than at a shared point,
// found on a grid of about one edge per cell.
std::vector<uint32_t> crossing_edges(const tbld_shim_pmesh_in *in) {
  std::vector<std::pair<uint32_t, uint32_t>> e; // first and second point of each ring edge
  for (size_t r = 0, b0 = 0; r < in->nrings; b0 += in->sizes[r++])
    for (size_t i = 0; i < in->sizes[r]; ++i) e.emplace_back((uint32_t)(b0 + i), (uint32_t)(b0 + (i + 1) % in->sizes[r]));
  auto pt = [&](uint32_t k) { return P2(in->xy[2 * k], in->xy[2 * k + 1]); };
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (const auto &x : e)
    for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], in->xy[2 * x.first + a]), hi[a] = std::max(hi[a], in->xy[2 * x.first + a]);
  int gn = std::max(1, std::min(1024, (int)std::sqrt((double)e.size())));
  double cell = std::max(std::max(hi[0] - lo[0], hi[1] - lo[1]) / gn, 1e-300);
  auto at = [&](double v, double v0) { return std::min(gn - 1, std::max(0, (int)std::floor((v - v0) / cell))); };
  std::vector<std::vector<uint32_t>> grid((size_t)gn * gn);
  for (uint32_t k = 0; k < e.size(); ++k) {
    P2 p = pt(e[k].first), q = pt(e[k].second);
    for (int j = at(std::min(p.y(), q.y()), lo[1]); j <= at(std::max(p.y(), q.y()), lo[1]); ++j)
      for (int i = at(std::min(p.x(), q.x()), lo[0]); i <= at(std::max(p.x(), q.x()), lo[0]); ++i) grid[(size_t)j * gn + i].push_back(k);
  }
  std::vector<uint8_t> hit(e.size(), 0);
  for (const auto &c : grid)
    for (size_t u = 0; u < c.size(); ++u)
      for (size_t w = u + 1; w < c.size(); ++w) {
        P2 a = pt(e[c[u]].first), b = pt(e[c[u]].second), p = pt(e[c[w]].first), q = pt(e[c[w]].second);
        if (a == b || p == q || (hit[c[u]] && hit[c[w]])) continue;
        bool shared = a == p || a == q || b == p || b == q;
        // edges with a point in common meet only there, unless they overlap along a line
        bool bad = shared ? CGAL::collinear(a, b, p) && CGAL::collinear(a, b, q) &&
                                (CGAL::collinear_are_strictly_ordered_along_line(a, p, b) ||
                                 CGAL::collinear_are_strictly_ordered_along_line(a, q, b) ||
                                 CGAL::collinear_are_strictly_ordered_along_line(p, a, q) ||
                                 CGAL::collinear_are_strictly_ordered_along_line(p, b, q))
                          : CGAL::do_intersect(K::Segment_2(a, b), K::Segment_2(p, q));
        if (bad) hit[c[u]] = hit[c[w]] = 1;
      }
  std::vector<uint32_t> out;
  for (uint32_t k = 0; k < e.size(); ++k)
    if (hit[k]) out.push_back(e[k].first);
  return out;
}

}  // namespace

extern "C" void tbld_shim_pmesh_free(tbld_shim_pmesh_out *o) {
  free(o->tri), free(o->new_xyz), free(o->split), free(o->keep), free(o->cross);
  o->tri = NULL, o->new_xyz = NULL, o->split = NULL, o->keep = NULL, o->cross = NULL;
}

namespace {

// The rings into the CDT, as constraints (ring_vh: each ring point's vertex); returns the ring points' count.
// Rings that cross in the plane: the crossing input edges into out, and a TBLD_EDEGENERATE error.
size_t insert_rings(CDT &cdt, const tbld_shim_pmesh_in *in, std::vector<Vertex> &ring_vh, tbld_shim_pmesh_out *out) {
  size_t base = 0;
  Face hint; // a ring's next point is near its last one: the walk to it starts there
  for (size_t r = 0; r < in->nrings; ++r) {
    std::vector<Vertex> v;
    for (size_t i = 0; i < in->sizes[r]; ++i) {
      size_t before = cdt.number_of_vertices(), k = base + i;
      Vertex h = cdt.insert(P2(in->xy[2 * k], in->xy[2 * k + 1]), hint);
      hint = cdt.dimension() == 2 ? h->face() : Face();
      if (cdt.number_of_vertices() > before) h->info().id = (uint32_t)k, h->info().z = in->z ? in->z[k] : 0;
      v.push_back(h), ring_vh[k] = h;
    }
    try {
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i] != v[(i + 1) % v.size()]) cdt.insert_constraint(v[i], v[(i + 1) % v.size()]);
    } catch (const CDT::Intersection_of_constraints_exception &) { // the caller may keep points that part them
      std::vector<uint32_t> c = crossing_edges(in);
      out->ncross = c.size();
      out->cross = tbld_shim::copy_out(c);
      throw tbld_shim::error{TBLD_EDEGENERATE, "rings that cross in the plane"};
    }
    base += in->sizes[r];
    hint = cdt.dimension() == 2 && !v.empty() ? v.back()->face() : Face(); // the constraints changed the faces
  }
  return base;
}

// Delaunay refinement to the options' angle, edge and area; on a height field the greedy check runs again
// after each pass (a TIN refined is another surface: the flips change it), a few times.
void refine_all(CDT &cdt, greedy &g, const tbld_shim_pmesh_in *in, tbld_shim_pmesh_out *out) {
  double s = std::sin(std::min(in->min_angle, 34.0) * M_PI / 180.0);
  double shortest = HUGE_VAL; // the shortest ring edge: no new edge shorter than half of it for the shape
  for (size_t r = 0, b0 = 0; r < in->nrings; b0 += in->sizes[r++])
    for (size_t i = 0; i < in->sizes[r]; ++i) {
      size_t j = b0 + (i + 1) % in->sizes[r], k = b0 + i;
      double l = std::hypot(in->xy[2 * j] - in->xy[2 * k], in->xy[2 * j + 1] - in->xy[2 * k + 1]);
      if (l > 0) shortest = std::min(shortest, l);
    }
  double min_edge = std::isfinite(shortest) ? 0.5 * shortest : 0;
  // its new points take their heights on the TIN as it was, then the greedy check puts back the candidates
  // it needs
  for (int pass = 0; pass < 4; ++pass) {
    CDT before;
    if (in->z) before = cdt;
    criteria crit(s * s, in->max_edge, in->max_area, min_edge, in->z ? &before : nullptr);
    out->capped |= refine(cdt, crit, in->max_steiner);
    drop_caps(cdt);
    if (!in->z) break;
    Face hint;
    for (Vertex v : cdt.finite_vertex_handles()) give_height(before, v, &hint);
    size_t had = g.inserted;
    g.run();
    if (g.inserted == had) break;
  }
}

// Numbers the refinement's new points (all inside: this mesher never splits a ring edge) into out.
void new_points(CDT &cdt, const tbld_shim_pmesh_in *in, tbld_shim_pmesh_out *out) {
  std::vector<Vertex> added;
  for (Vertex v : cdt.finite_vertex_handles())
    if (v->info().id >= UINT32_MAX - 1) v->info().id = (uint32_t)(in->npts + added.size()), added.push_back(v);
  out->nnew = added.size();
  out->new_xyz = (double *)tbld__malloc(3 * added.size() + 1, sizeof(double));
  if (!out->new_xyz) throw std::bad_alloc();
  for (size_t k = 0; k < added.size(); ++k) {
    const P2 &p = added[k]->point();
    out->new_xyz[3 * k] = p.x(), out->new_xyz[3 * k + 1] = p.y(), out->new_xyz[3 * k + 2] = in->z ? added[k]->info().z : 0;
  }
}

// A face still bad whose smallest angle is not between two ring edges: the ring edge to split for it (in the
// middle, on both sides of the chain), appended to req as its two ends.
void split_request(const CDT &cdt, Face f, const tbld_shim_pmesh_in *in, size_t nring, std::vector<uint32_t> &req) {
  double ang[3], a3[3];
  for (int k = 0; k < 3; ++k)
    ang[k] = corner_angle(f->vertex(k)->point(), f->vertex(CDT::ccw(k))->point(), f->vertex(CDT::cw(k))->point());
  angles3(f, a3);
  int k = smallest(ang), k3 = smallest(a3);
  // on a height field, a sliver in 3D on a slope counts as bad as one in plan (below PLAN_FLOOR_DEG)
  bool bad3 = in->z && a3[k3] < SLIVER_DEG && ang[k] < PLAN_FLOOR_DEG, bad2 = ang[k] < in->min_angle;
  if (bad3 && !bad2) k = k3;
  const P2 &a = f->vertex(0)->point(), &b = f->vertex(1)->point(), &c = f->vertex(2)->point();
  double l2[3] = {CGAL::squared_distance(a, b), CGAL::squared_distance(b, c), CGAL::squared_distance(c, a)};
  double lmax = std::max({l2[0], l2[1], l2[2]}), lmin = std::min({l2[0], l2[1], l2[2]});
  bool big = (in->max_edge > 0 && lmax > in->max_edge * in->max_edge) ||
             (in->max_area > 0 && std::fabs(CGAL::area(a, b, c)) > in->max_area);
  // a face narrower than split_floor lies in a strip of the polygon thinner than its tolerance (a wall a
  // few centimetres high where two roof heights meet): ring points would not mend it, only cut the rings
  // (and the neighbours' faces) again and again; it is reported instead. On a TIN only when its corners
  // are all ring points (as sliver() counts it forced): its tolerance is metres, and a needle to an inner
  // point (beside a ring edge a few millimetres long, say) is no strip of it
  bool narrow = (all_ring(f, nring) || !in->z) && 2 * std::fabs(CGAL::area(a, b, c)) < in->split_floor * std::sqrt(lmax);
  bool thin = (bad2 || bad3) && !(f->is_constrained(CDT::ccw(k)) && f->is_constrained(CDT::cw(k))) && !narrow;
  if (!big && !thin) return;
  int best = -1; // the longest ring edge: for the shape, when at least 1.2 times the face's shortest edge
  double len = big ? 0 : 1.44 * lmin;
  for (int e = 0; e < 3; ++e) {
    Vertex u = f->vertex(CDT::ccw(e)), w = f->vertex(CDT::cw(e));
    if (!f->is_constrained(e) || u->info().id >= nring || w->info().id >= nring) continue;
    double l = CGAL::squared_distance(u->point(), w->point());
    if (l > len) len = l, best = e;
  }
  if (best >= 0) {
    req.push_back(f->vertex(CDT::ccw(best))->info().id), req.push_back(f->vertex(CDT::cw(best))->info().id);
    return;
  }
  // a sliver with none of its own (the end of a thin strip, its long edges diagonals): the longest ring
  // edge at one of its corners
  uint32_t ends[2] = {UINT32_MAX, UINT32_MAX};
  for (int c3 = 0; c3 < 3 && thin && std::min(ang[k], a3[k3]) < SLIVER_DEG; ++c3) {
    Vertex u = f->vertex(c3);
    if (u->info().id >= nring) continue;
    CDT::Edge_circulator ec = cdt.incident_edges(u), ed = ec;
    do {
      if (cdt.is_infinite(*ec) || !cdt.is_constrained(*ec)) continue;
      Vertex x = ec->first->vertex(CDT::ccw(ec->second)), y = ec->first->vertex(CDT::cw(ec->second));
      if (x->info().id >= nring || y->info().id >= nring) continue;
      double l = CGAL::squared_distance(x->point(), y->point());
      if (l > len) len = l, ends[0] = x->info().id, ends[1] = y->info().id;
    } while (++ec != ed);
  }
  if (ends[0] != UINT32_MAX) req.push_back(ends[0]), req.push_back(ends[1]);
}

// The faces inside the polygon into out, with their smallest angle and slivers.
void faces_out(CDT &cdt, const tbld_shim_pmesh_in *in, size_t nring, tbld_shim_pmesh_out *out) {
  std::vector<uint32_t> tri;
  double amin = 180;
  size_t below = 0;
  for (Face f : cdt.finite_face_handles())
    if (f->is_in_domain()) {
      for (int k = 0; k < 3; ++k) tri.push_back(f->vertex(k)->info().id);
      double a = min_angle_deg(f->vertex(0)->point(), f->vertex(1)->point(), f->vertex(2)->point());
      amin = std::min(amin, a);
      below += a < in->min_angle;
      int sl = sliver(f, nring, in->split_floor, in->z != nullptr);
      out->slivers += sl == 1, out->slivers_forced += sl == 2;
    }
  out->tri = tbld_shim::copy_out(tri);
  out->ntri = tri.size() / 3, out->min_angle = tri.empty() ? 0 : amin, out->below = below;
}

}  // namespace

extern "C" int tbld_shim_polygon_mesh(tbld_context *ctx, const tbld_shim_pmesh_in *in, tbld_shim_pmesh_out *out) {
  *out = tbld_shim_pmesh_out();
  return tbld_shim::guard(ctx, "polygon meshing", [&] {
    CDT cdt;
    std::vector<Vertex> ring_vh(in->npts);
    size_t nring = insert_rings(cdt, in, ring_vh, out);
    tbld_shim::mark_nesting(cdt);
    for (Face f : cdt.all_face_handles()) f->set_in_domain(!cdt.is_infinite(f) && f->info().nesting % 2 == 1);
    size_t nz = in->z ? in->npts : 0; // the greedy state: height fields only
    greedy g{in, nring, cdt, ring_vh, std::vector<Face>(nz), std::vector<double>(nz, 0)};
    if (in->z) g.run();
    if (in->min_angle > 0 || in->max_edge > 0 || in->max_area > 0) {
      refine_all(cdt, g, in, out);
      std::vector<uint32_t> req;
      for (Face f : cdt.finite_face_handles())
        if (in->split_requests && f->is_in_domain()) split_request(cdt, f, in, nring, req);
      out->nsplit = req.size() / 2;
      out->split = tbld_shim::copy_out(req);
      if (in->z) finish_slivers(cdt, in, nring);
      new_points(cdt, in, out);
    }
    out->inserted = g.inserted, out->max_err = g.max_err, out->nkeep = g.keep_req.size();
    out->keep = tbld_shim::copy_out(g.keep_req);
    faces_out(cdt, in, nring, out);
    return TBLD_OK;
  });
}
