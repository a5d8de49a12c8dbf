// The passes that mend slivers in a height field's TIN: points where Mesh_2 would put none, refinement points
// removed, and flips, each kept only where the faces get better in 3D and stay within the TIN's bound.
#include "tin_cdt.hpp"

#include <CGAL/Polygon_2_algorithms.h>

#include <set>

namespace tbld_tin {

namespace {

// The input's faces of a height field on a grid of about one face per cell, for the faces near a place.
struct input_grid {
  const tbld_shim_pmesh_in *in;
  double x0 = 0, y0 = 0, cell = 1;
  int gn = 1;
  std::vector<uint32_t> start = {}, tris = {}, stamp = {};
  uint32_t tag = 0;

  int at(double v, double v0) const { return std::min(gn - 1, std::max(0, (int)std::floor((v - v0) / cell))); }
  void box(size_t t, double b[4]) const {
    b[0] = b[1] = HUGE_VAL, b[2] = b[3] = -HUGE_VAL;
    for (int k = 0; k < 3; ++k) {
      const double *q = in->xy + 2 * in->in_tris[3 * t + k];
      b[0] = std::min(b[0], q[0]), b[1] = std::min(b[1], q[1]), b[2] = std::max(b[2], q[0]), b[3] = std::max(b[3], q[1]);
    }
  }
  void build() {
    double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
    for (size_t i = 0; i < in->npts; ++i)
      for (int a = 0; a < 2; ++a) lo[a] = std::min(lo[a], in->xy[2 * i + a]), hi[a] = std::max(hi[a], in->xy[2 * i + a]);
    gn = std::max(1, std::min(1024, (int)std::sqrt((double)in->nin)));
    x0 = lo[0], y0 = lo[1], cell = std::max(std::max(hi[0] - lo[0], hi[1] - lo[1]) / gn, 1e-300);
    size_t nc = (size_t)gn * gn;
    start.assign(nc + 1, 0);
    auto cells = [&](size_t t, auto fn) { // fn(cell) for each cell under face t's box
      double b[4];
      box(t, b);
      for (int j = at(b[1], y0); j <= at(b[3], y0); ++j)
        for (int i = at(b[0], x0); i <= at(b[2], x0); ++i) fn((size_t)j * gn + i);
    };
    for (size_t t = 0; t < in->nin; ++t) cells(t, [&](size_t c) { ++start[c + 1]; });
    for (size_t c = 0; c < nc; ++c) start[c + 1] += start[c];
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    tris.resize(start[nc]);
    for (size_t t = 0; t < in->nin; ++t) cells(t, [&](size_t c) { tris[fill[c]++] = (uint32_t)t; });
    stamp.assign(in->nin, 0);
  }
  template <class F> void each(const double b[4], F fn) {
    if (start.empty()) build();
    ++tag;
    for (int j = at(b[1], y0); j <= at(b[3], y0); ++j)
      for (int i = at(b[0], x0); i <= at(b[2], x0); ++i) {
        size_t c = (size_t)j * gn + i;
        for (uint32_t k = start[c]; k < start[c + 1]; ++k)
          if (stamp[tris[k]] != tag) stamp[tris[k]] = tag, fn(tris[k]);
      }
  }
};

// A triangle in 3D (a face of a TIN, tried or made).
struct T3 {
  P3 p[3];
};

// The largest vertical distance of the input to the faces t (one sheet over their union in plan): at the
// input's points inside them and where its edges cross theirs.
double faces_error(input_grid &G, const std::vector<T3> &t) {
  const tbld_shim_pmesh_in *in = G.in;
  double b[4] = {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, worst = 0;
  for (const T3 &f : t)
    for (const P3 &p : f.p) b[0] = std::min(b[0], p.x), b[1] = std::min(b[1], p.y), b[2] = std::max(b[2], p.x), b[3] = std::max(b[3], p.y);
  G.each(b, [&](uint32_t k3) {
    for (int k = 0; k < 3; ++k) {
      uint32_t s = in->in_tris[3 * k3 + k], e = in->in_tris[3 * k3 + (k + 1) % 3];
      double x = in->xy[2 * s], y = in->xy[2 * s + 1], ex = in->xy[2 * e] - x, ey = in->xy[2 * e + 1] - y, z;
      for (const T3 &f : t) {
        if (plane_at(f.p[0], f.p[1], f.p[2], x, y, &z)) worst = std::max(worst, std::fabs(in->z[s] - z));
        for (int j = 0; j < 3; ++j) { // where input edge s-e crosses edge p-q of the face
          const P3 &p = f.p[j], &q = f.p[(j + 1) % 3];
          double dx = q.x - p.x, dy = q.y - p.y, den = dx * ey - dy * ex;
          if (den == 0) continue;
          double rx = x - p.x, ry = y - p.y, tq = (rx * ey - ry * ex) / den, te = (rx * dy - ry * dx) / den;
          if (tq < 0 || tq > 1 || te < 0 || te > 1) continue;
          worst = std::max(worst, std::fabs(in->z[s] + te * (in->z[e] - in->z[s]) - p.z - tq * (q.z - p.z)));
        }
      }
    }
  });
  return worst;
}

// 0: face f has no angle below SLIVER_DEG in 3D; 2: it has, forced by the input (that corner lies between two
// of the polygon's edges; or all three corners are ring points and the face is narrower than floor: the rings
// pass that near each other; or, on a TIN, its plan angles are all PLAN_FLOOR_DEG or more: a cliff steeper than
// about 87 degrees, where the DEM's own faces are needles); 1: it has, though the input does not force it.
int sliver(const Vertex v[3], const bool con[3], size_t nring, double floor, bool tin) {
  P3 p[3] = {lift(v[0]), lift(v[1]), lift(v[2])};
  if (!below_sliver(p[0], p[1], p[2])) return 0;
  double a3[3];
  for (int k = 0; k < 3; ++k) a3[k] = corner_angle3(p[k], p[(k + 1) % 3], p[(k + 2) % 3]);
  int k = smallest(a3);
  if (a3[k] >= SLIVER_DEG) return 0;
  if (con[(k + 1) % 3] && con[(k + 2) % 3]) return 2;
  if (tin && min_angle_deg(v[0]->point(), v[1]->point(), v[2]->point()) >= PLAN_FLOOR_DEG) return 2;
  double l2max = 0;
  for (int e = 0; e < 3; ++e) {
    const P3 &a = p[e], &b = p[(e + 1) % 3];
    l2max = std::max(l2max, (b.x - a.x) * (b.x - a.x) + (b.y - a.y) * (b.y - a.y) + (b.z - a.z) * (b.z - a.z));
  }
  bool ring = v[0]->info().id < nring && v[1]->info().id < nring && v[2]->info().id < nring;
  return ring && twice_area3(p[0], p[1], p[2]) < floor * std::sqrt(l2max) ? 2 : 1;
}

// A point that mends a bad face: tried where Mesh_2 would not put one (its circumcentre encroaches a ring edge,
// or lies outside the polygon), on the bisector of the edge facing the face's smallest angle in 3D. Inserted
// when the faces it would make are better in 3D than the faces it would remake and as near the input; its height
// is the input's there.
struct mender {
  CDT &cdt;
  const tbld_shim_pmesh_in *in;
  size_t nring;
  input_grid &G;
  size_t added = 0;

  // The input's height at (x, y) (false outside its faces).
  bool input_z(double x, double y, double *z) {
    double b[4] = {x, y, x, y};
    bool found = false;
    G.each(b, [&](uint32_t t) {
      const uint32_t *v = in->in_tris + 3 * t;
      P3 p[3];
      for (int k = 0; k < 3; ++k) p[k] = {in->xy[2 * v[k]], in->xy[2 * v[k] + 1], in->z[v[k]]};
      if (!found) found = plane_at(p[0], p[1], p[2], x, y, z);
    });
    return found;
  }

  // The smallest 3D angle of the faces point q would make, and of those it would remake; false when q cannot go
  // in (not inside a face of the polygon), or the faces it makes would leave the TIN's bound (or go further from
  // the input than those they remake). *z: q's height, the input's there.
  bool trial(const P2 &q, Face hint, double *made, double *remade, double *z, Face *loc) {
    CDT::Locate_type lt;
    int li;
    Face f = cdt.locate(q, lt, li, hint);
    if (lt != CDT::FACE || cdt.is_infinite(f) || !f->is_in_domain()) return false;
    if (!input_z(q.x(), q.y(), z)) *z = plane_z(f, q.x(), q.y());
    *loc = f;
    std::vector<Face> faces;
    std::vector<CDT::Edge> edges;
    cdt.get_conflicts_and_boundary(q, std::back_inserter(faces), std::back_inserter(edges), f);
    std::vector<T3> was, now;
    *remade = 180, *made = 180;
    for (Face g : faces) {
      if (cdt.is_infinite(g) || !g->is_in_domain()) return false;
      T3 t{{lift(g->vertex(0)), lift(g->vertex(1)), lift(g->vertex(2))}};
      was.push_back(t), *remade = std::min(*remade, min3(t.p[0], t.p[1], t.p[2]));
    }
    P3 p{q.x(), q.y(), *z};
    for (const CDT::Edge &e : edges) {
      Vertex u = e.first->vertex(CDT::ccw(e.second)), w = e.first->vertex(CDT::cw(e.second));
      if (cdt.is_infinite(u) || cdt.is_infinite(w)) return false;
      T3 t{{p, lift(u), lift(w)}};
      now.push_back(t), *made = std::min(*made, min3(t.p[0], t.p[1], t.p[2]));
    }
    return *made > *remade + 1e-9 && faces_error(G, now) <= std::max(in->tol, faces_error(G, was));
  }

  // Face (a, b, c) (still a face): the best of its candidate points in, when it helps.
  bool mend(Vertex a, Vertex b, Vertex c) {
    Face f;
    if (!cdt.is_face(a, b, c, f) || !f->is_in_domain()) return false;
    if (sliver(f, nring, in->split_floor, true) != 1) return false;
    double ang[3];
    angles3(f, ang);
    int k = smallest(ang);
    const P2 &p = f->vertex(k)->point(), &u = f->vertex(CDT::ccw(k))->point(), &w = f->vertex(CDT::cw(k))->point();
    std::vector<P2> cand{CGAL::circumcenter(p, u, w)};
    double mx = 0.5 * (u.x() + w.x()), my = 0.5 * (u.y() + w.y()), ex = w.x() - u.x(), ey = w.y() - u.y();
    double len = std::hypot(ex, ey), nx = -ey / len, ny = ex / len; // towards p: u w p turns left
    double reach = (p.x() - mx) * nx + (p.y() - my) * ny;
    for (double h : {0.87, 0.5, 1.7, 3.5, 7.0, 14.0})
      if (h * len < 0.9 * reach) cand.emplace_back(mx + h * len * nx, my + h * len * ny);
    cand.push_back(CGAL::centroid(p, u, w));
    double best = ang[k], z = 0, bz = 0;
    int pick = -1;
    Face loc, bloc;
    for (size_t j = 0; j < cand.size(); ++j) {
      double made, remade;
      if (trial(cand[j], f, &made, &remade, &z, &loc) && made > best) best = made, pick = (int)j, bz = z, bloc = loc;
    }
    if (pick < 0) return false;
    Vertex v = cdt.insert(cand[pick], bloc);
    v->info().id = UINT32_MAX - 1, v->info().z = bz;
    CDT::Face_circulator fc = cdt.incident_faces(v), done(fc);
    do fc->set_in_domain(true); while (++fc != done);
    ++added;
    return true;
  }

  void run(size_t budget) {
    for (int pass = 0; pass < 6 && added < budget; ++pass) {
      std::vector<Vertex> bad;
      for (Face f : cdt.finite_face_handles())
        if (f->is_in_domain() && below_sliver(lift(f->vertex(0)), lift(f->vertex(1)), lift(f->vertex(2))))
          for (int i = 0; i < 3; ++i) bad.push_back(f->vertex(i));
      size_t had = added;
      for (size_t i = 0; i + 2 < bad.size() && added < budget; i += 3) mend(bad[i], bad[i + 1], bad[i + 2]);
      if (added == had) break;
    }
  }
};

// Refinement points at a corner of a sliver the input does not force (a cap against an input edge the TIN took
// after them, say) go again where the faces that fill their place have fewer such slivers (or as many, with a
// larger smallest angle in 3D) and stay as near the input. Returns how many went.
size_t drop_steiner(CDT &cdt, const tbld_shim_pmesh_in *in, size_t nring, input_grid &G) {
  size_t gone = 0;
  auto tally = [&](const std::vector<Face> &fs, double *m, std::vector<T3> &t) {
    int u = 0;
    *m = 180, t.clear();
    for (Face f : fs) {
      T3 x{{lift(f->vertex(0)), lift(f->vertex(1)), lift(f->vertex(2))}};
      t.push_back(x), *m = std::min(*m, min3(x.p[0], x.p[1], x.p[2]));
      u += sliver(f, nring, in->split_floor, true) == 1;
    }
    return u;
  };
  for (int pass = 0; pass < 4; ++pass) {
    std::vector<Vertex> cand; // in the faces' order (not by address: the same output every run)
    std::set<Vertex> seen;
    for (Face f : cdt.finite_face_handles())
      if (f->is_in_domain() && sliver(f, nring, in->split_floor, true) == 1)
        for (int k = 0; k < 3; ++k)
          if (f->vertex(k)->info().id >= UINT32_MAX - 1 && seen.insert(f->vertex(k)).second) cand.push_back(f->vertex(k));
    size_t had = gone;
    for (Vertex v : cand) {
      std::vector<Face> old, made;
      CDT::Face_circulator fc = cdt.incident_faces(v), fd = fc;
      do old.push_back(fc);
      while (++fc != fd);
      double old_m, m;
      std::vector<T3> told, tnew;
      int old_u = tally(old, &old_m, told);
      P2 at = v->point();
      double z = v->info().z;
      remove_inner(cdt, v, &made);
      int u = tally(made, &m, tnew);
      if ((u < old_u || (u == old_u && m > old_m)) && faces_error(G, tnew) <= std::max(in->tol, faces_error(G, told))) {
        ++gone;
        continue;
      }
      Vertex w = cdt.insert(at, made.empty() ? Face() : made.front()); // back as it was
      w->info().id = UINT32_MAX - 1, w->info().z = z;
      CDT::Face_circulator gc = cdt.incident_faces(w), gd = gc;
      do gc->set_in_domain(true); while (++gc != gd);
    }
    if (gone == had) break;
  }
  return gone;
}

// On a height field, faces below SLIVER_DEG in 3D (on a slope, or beside a short ring edge) are flipped with a
// neighbour of the polygon where that leaves the pair fewer slivers the input does not force (or as many, with
// a larger smallest angle in 3D), and keeps the TIN within its bound of the input (or no further from it than
// before). No point moves and no ring edge changes: the polygons beside see nothing. Returns the flips made.
size_t flip_slivers(CDT &cdt, const tbld_shim_pmesh_in *in, size_t nring, input_grid &G) {
  size_t flips = 0;
  // the slivers not forced among faces a b c and d e f (con: their edges' constraints, opposite each corner),
  // and their smallest angle in 3D
  auto score = [&](const Vertex t[6], const bool con[6], double *m) {
    *m = std::min(min3(lift(t[0]), lift(t[1]), lift(t[2])), min3(lift(t[3]), lift(t[4]), lift(t[5])));
    return (sliver(t, con, nring, in->split_floor, true) == 1) + (sliver(t + 3, con + 3, nring, in->split_floor, true) == 1);
  };
  for (int pass = 0; pass < 8; ++pass) {
    std::vector<Face> bad;
    for (Face f : cdt.finite_face_handles())
      if (f->is_in_domain() && sliver(f, nring, in->split_floor, true) != 0) bad.push_back(f);
    size_t before = flips;
    for (Face f : bad) {
      if (sliver(f, nring, in->split_floor, true) == 0) continue; // mended by an earlier flip
      int best = -1, best_u = 3;
      double best_m = 0;
      for (int i = 0; i < 3; ++i) {
        Face g = f->neighbor(i);
        if (f->is_constrained(i) || cdt.is_infinite(g) || !g->is_in_domain()) continue;
        Vertex vp = f->vertex(i), vu = f->vertex(CDT::ccw(i)), vw = f->vertex(CDT::cw(i));
        Vertex vq = g->vertex(cdt.mirror_index(f, i));
        if (CGAL::orientation(vp->point(), vu->point(), vq->point()) != CGAL::LEFT_TURN ||
            CGAL::orientation(vp->point(), vq->point(), vw->point()) != CGAL::LEFT_TURN)
          continue; // not convex in plan: the other diagonal would fold the TIN
        if (vp->info().id < nring && vq->info().id < nring) continue; // an edge between ring points: the
                                                                        // polygon beside may have it too
        bool cu = f->is_constrained(CDT::ccw(i)), cw = f->is_constrained(CDT::cw(i)); // f's edges p-w, p-u
        bool gu = g->is_constrained(g->index(vu)), gw = g->is_constrained(g->index(vw)); // g's edges q-w, u-q
        Vertex was[6] = {vp, vu, vw, vq, vw, vu}, now[6] = {vp, vu, vq, vp, vq, vw};
        bool was_c[6] = {false, cu, cw, false, gw, gu}, now_c[6] = {gw, false, cw, gu, cu, false};
        double old_m, m;
        int old_u = score(was, was_c, &old_m), u = score(now, now_c, &m);
        if (u > old_u || (u == old_u && m <= old_m) || u > best_u || (u == best_u && m <= best_m)) continue;
        P3 p = lift(vp), a = lift(vu), w = lift(vw), q = lift(vq);
        double e_new = faces_error(G, {{{p, a, q}}, {{p, q, w}}}), e_old = faces_error(G, {{{p, a, w}}, {{q, w, a}}});
        if (e_new > std::max(in->tol, e_old)) continue;
        best = i, best_u = u, best_m = m;
      }
      if (best >= 0) cdt.flip(f, best), ++flips;
    }
    if (flips == before) break;
  }
  return flips;
}

}  // namespace

void remove_inner(CDT &cdt, Vertex v, std::vector<Face> *made) {
  std::vector<Vertex> star;
  CDT::Vertex_circulator vc = cdt.incident_vertices(v), vd = vc;
  do star.push_back(vc);
  while (++vc != vd);
  std::vector<P2> poly;
  for (Vertex u : star) poly.push_back(u->point());
  cdt.remove(v);
  for (Vertex u : star) {
    CDT::Face_circulator fc = cdt.incident_faces(u), fd = fc;
    do {
      if (cdt.is_infinite(fc) || fc->is_in_domain()) continue;
      bool mine = true;
      for (int k = 0; k < 3 && mine; ++k) mine = std::find(star.begin(), star.end(), fc->vertex(k)) != star.end();
      P2 c = CGAL::centroid(fc->vertex(0)->point(), fc->vertex(1)->point(), fc->vertex(2)->point());
      if (mine && CGAL::bounded_side_2(poly.begin(), poly.end(), c, K()) == CGAL::ON_BOUNDED_SIDE) {
        fc->set_in_domain(true);
        if (made) made->push_back(fc);
      }
    } while (++fc != fd);
  }
}

int sliver(const Face &f, size_t nring, double floor, bool tin) {
  Vertex v[3] = {f->vertex(0), f->vertex(1), f->vertex(2)};
  bool con[3] = {f->is_constrained(0), f->is_constrained(1), f->is_constrained(2)};
  return sliver(v, con, nring, floor, tin);
}

void finish_slivers(CDT &cdt, const tbld_shim_pmesh_in *in, size_t nring) {
  input_grid G{in}; // built at the first face tried, for all passes
  mender m{cdt, in, nring, G};
  m.run(in->max_steiner);
  drop_steiner(cdt, in, nring, G);
  flip_slivers(cdt, in, nring, G);
}

}  // namespace tbld_tin
