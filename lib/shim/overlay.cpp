// Footprint overlay: the planar subdivision of all footprint rings (CGAL arrangement, exact), each face
// with the footprints covering it, the one whose roof is highest, and its block (covered faces joined
// through edges).
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <vector>

#include "copy_out.hpp"
#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef CGAL::Arr_segment_traits_2<K> Seg_traits;
typedef CGAL::Arr_consolidated_curve_data_traits_2<Seg_traits, int> Traits;
struct face_data {
  std::vector<int> cover;  // footprints covering the face, sorted
  int id = -1;             // index among bounded faces
  bool seen = false;
};
typedef CGAL::Arr_extended_dcel<Traits, int, int, face_data> Dcel;
typedef CGAL::Arrangement_2<Traits, Dcel> Arr;

// a XOR b for sorted vectors
std::vector<int> toggle(const std::vector<int> &a, std::vector<int> b) {
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end()), b.end());
  std::vector<int> out;
  std::set_symmetric_difference(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

// Exact CDT of one covered face (outer boundary and holes, as arrangement vertices): triangles appended
// to out as arrangement vertex ids, counter-clockwise.
typedef CGAL::Triangulation_vertex_base_with_info_2<int, K> Cvb;
struct cface {
  int nesting = -1;
};
typedef CGAL::Triangulation_face_base_with_info_2<cface, K> Cfbi;
typedef CGAL::Constrained_triangulation_face_base_2<K, Cfbi> Cfb;
typedef CGAL::Triangulation_data_structure_2<Cvb, Cfb> Ctds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Ctds, CGAL::No_constraint_intersection_tag> CDT;

template <class Id>
void triangulate_face(Arr::Face_const_handle f, std::vector<uint32_t> &out, Id id) {
  CDT cdt;
  auto ring = [&](Arr::Ccb_halfedge_const_circulator c) {
    Arr::Ccb_halfedge_const_circulator h = c;
    do {
      CDT::Vertex_handle a = cdt.insert(h->source()->point()), b = cdt.insert(h->target()->point());
      a->info() = (int)id(h->source());
      b->info() = (int)id(h->target());
      cdt.insert_constraint(a, b);
    } while (++h != c);
  };
  ring(f->outer_ccb());
  for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) ring(*i);
  // nesting by flood fill across constraints, as in cdt.cpp
  std::vector<CDT::Face_handle> queue{cdt.infinite_face()}, next;
  cdt.infinite_face()->info().nesting = 0;
  for (int level = 0; !queue.empty(); ++level) {
    for (size_t q = 0; q < queue.size(); ++q)
      for (int i = 0; i < 3; ++i) {
        CDT::Face_handle n = queue[q]->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(CDT::Edge(queue[q], i))) next.push_back(n);
        else n->info().nesting = level, queue.push_back(n);
      }
    queue.clear();
    for (CDT::Face_handle n : next)
      if (n->info().nesting == -1) n->info().nesting = level + 1, queue.push_back(n);
    next.clear();
  }
  for (auto t = cdt.finite_faces_begin(); t != cdt.finite_faces_end(); ++t)
    if (t->info().nesting % 2 == 1)
      for (int k = 0; k < 3; ++k) out.push_back((uint32_t)t->vertex(k)->info());
}

int find(std::vector<int> &up, int a) {
  while (up[a] != a) a = up[a] = up[up[a]];
  return a;
}


// The coverage of every face (walking from the unbounded face, crossing an edge toggles the footprints
// whose rings hold it) and ids for the bounded ones; returns, per bounded face id, the covering footprint
// with the highest roof (-1: uncovered).
std::vector<int> cover_faces(Arr &arr, const std::vector<double> &roof) {
  std::vector<Arr::Face_handle> queue{arr.unbounded_face()};
  arr.unbounded_face()->data().seen = true;
  for (size_t qi = 0; qi < queue.size(); ++qi) {
    Arr::Face_handle f = queue[qi];
    auto visit = [&](Arr::Ccb_halfedge_circulator c) {
      Arr::Ccb_halfedge_circulator h = c;
      do {
        Arr::Face_handle g = h->twin()->face();
        if (!g->data().seen) {
          std::vector<int> ids(h->curve().data().begin(), h->curve().data().end());
          g->data().cover = toggle(f->data().cover, ids);
          g->data().seen = true;
          queue.push_back(g);
        }
      } while (++h != c);
    };
    if (!f->is_unbounded()) visit(f->outer_ccb());
    for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) visit(*i);
  }
  int nb = 0;
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f)
    if (!f->is_unbounded()) f->data().id = nb++;
  std::vector<int> fp(nb, -1);
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (f->is_unbounded() || f->data().cover.empty()) continue;
    int best = -1;
    for (int c : f->data().cover)
      if (best < 0 || roof[c] > roof[best]) best = c;
    fp[f->data().id] = best;
  }
  return fp;
}

// Whether the roofs h of the cells around a vertex (counter-clockwise, -inf where uncovered) would make
// the block's shell pinch: some height z at which the cells reaching z form more than one arc within a
// run of covered cells (four walls at one vertical edge). Runs apart from each other (a corner touch) are
// not a pinch: those get their own vertex copies.
bool pinched(const std::vector<double> &h) {
  size_t k = h.size(), start = k;
  for (size_t i = 0; i < k; ++i)
    if (std::isinf(h[i])) start = i;
  for (size_t i = 0; i < k; ++i) {
    double z = h[i];
    if (std::isinf(z)) continue;
    size_t arcs = 0;
    if (start == k) { // all covered: arcs around the circle
      for (size_t j = 0; j < k; ++j) arcs += h[j] >= z && h[(j + k - 1) % k] < z;
      if (arcs > 1) return true;
      continue;
    }
    // the run holding cell i, from the uncovered cell before it to the one after
    size_t a = i, b = i;
    while (!std::isinf(h[(a + k - 1) % k])) a = (a + k - 1) % k;
    while (!std::isinf(h[(b + 1) % k])) b = (b + 1) % k;
    for (size_t j = a;; j = (j + 1) % k) {
      arcs += h[j] >= z && (j == a || h[(j + k - 1) % k] < z);
      if (j == b) break;
    }
    if (arcs > 1) return true;
  }
  return false;
}

// The point at t along v->w: its rounding when that still lies on the edge (an axis-parallel one, say), so
// the arrangement sees plain doubles, else the exact point.
K::Point_2 on_edge(const K::Point_2 &v, const K::Point_2 &w, double t) {
  K::Point_2 exact = v + (w - v) * K::FT(t), rounded(CGAL::to_double(exact.x()), CGAL::to_double(exact.y()));
  return CGAL::collinear(v, rounded, w) && CGAL::collinear_are_strictly_ordered_along_line(v, rounded, w) ? rounded
                                                                                                      : exact;
}

// Where the cells around a vertex would pinch the shell, a small cell (radius kPinch, less where other
// edges come closer) is laid around it at the highest roof there, as one more footprint aliased to the
// highest one: then every vertex has at most three cells around it, or cells of one height. Its ring goes
// into curves; returns how many were added.
constexpr double kPinch = 0.05;
size_t add_pinch_cells(const Arr &arr, const std::vector<int> &fp, std::vector<double> &roof, std::vector<int> &alias,
                       std::vector<Traits::Curve_2> &curves) {
  struct spoke {
    double ang, len;
    K::Point_2 w;
    double h;
    int fp;
  };
  std::vector<std::pair<Arr::Vertex_const_handle, std::vector<spoke>>> found;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    if (v->degree() < 4) continue;
    std::vector<spoke> sp;
    double px = CGAL::to_double(v->point().x()), py = CGAL::to_double(v->point().y());
    Arr::Halfedge_around_vertex_const_circulator c = v->incident_halfedges(), h = c;
    do {
      Arr::Halfedge_const_handle o = h->twin(); // from v; the face on its left lies counter-clockwise of it
      double dx = CGAL::to_double(o->target()->point().x()) - px, dy = CGAL::to_double(o->target()->point().y()) - py;
      int f = o->face()->is_unbounded() ? -1 : fp[o->face()->data().id];
      sp.push_back({std::atan2(dy, dx), std::hypot(dx, dy), o->target()->point(), f >= 0 ? roof[f] : -HUGE_VAL, f});
    } while (++h != c);
    std::sort(sp.begin(), sp.end(), [](const spoke &a, const spoke &b) { return a.ang < b.ang; });
    std::vector<double> hs;
    for (const spoke &s : sp) hs.push_back(s.h);
    if (pinched(hs)) found.emplace_back(v, sp);
  }
  if (found.empty()) return 0;
  struct seg {
    double ax, ay, bx, by;
    Arr::Vertex_const_handle s, t;
  };
  std::vector<seg> segs;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
    segs.push_back({CGAL::to_double(e->source()->point().x()), CGAL::to_double(e->source()->point().y()),
                    CGAL::to_double(e->target()->point().x()), CGAL::to_double(e->target()->point().y()), e->source(),
                    e->target()});
  for (auto &[v, sp] : found) {
    double px = CGAL::to_double(v->point().x()), py = CGAL::to_double(v->point().y()), dmin = HUGE_VAL;
    for (const seg &g : segs) { // the nearest thing not touching v: its edges' far ends, other edges
      if (g.s == v || g.t == v) continue;
      double ux = g.bx - g.ax, uy = g.by - g.ay, L2 = ux * ux + uy * uy;
      double t = L2 > 0 ? std::clamp(((px - g.ax) * ux + (py - g.ay) * uy) / L2, 0.0, 1.0) : 0.0;
      dmin = std::min(dmin, std::hypot(g.ax + t * ux - px, g.ay + t * uy - py));
    }
    for (const spoke &s : sp) dmin = std::min(dmin, s.len);
    double d = std::min(kPinch, 0.3 * dmin), top = -HUGE_VAL;
    int best = -1;
    for (const spoke &s : sp)
      if (s.fp >= 0 && (best < 0 || s.h > top)) top = s.h, best = s.fp;
    std::vector<K::Point_2> ring;
    for (size_t i = 0; i < sp.size(); ++i) {
      ring.push_back(on_edge(v->point(), sp[i].w, d / sp[i].len));
      double a = sp[i].ang, gap = (i + 1 < sp.size() ? sp[i + 1].ang : sp[0].ang + 2 * M_PI) - a;
      int extra = (int)std::ceil(gap / (2 * M_PI / 3)) - 1; // chords over less than 120 degrees stay in their cell
      for (int j = 1; j <= extra; ++j) {
        double b = a + gap * j / (extra + 1);
        ring.push_back(K::Point_2(px + d * std::cos(b), py + d * std::sin(b)));
      }
    }
    int id = (int)roof.size();
    roof.push_back(top);
    alias.push_back(alias[best]);
    for (size_t i = 0; i < ring.size(); ++i)
      curves.push_back(Traits::Curve_2(Seg_traits::Curve_2(ring[i], ring[(i + 1) % ring.size()]), id));
  }
  return found.size();
}

// The ring edges of every footprint, as curves tagged with their footprint.
std::vector<Traits::Curve_2> ring_curves(size_t nfp, const double *const *xy, const size_t *const *sizes,
                                         const size_t *nrings) {
  std::vector<Traits::Curve_2> curves;
  for (size_t f = 0; f < nfp; ++f) {
    size_t off = 0;
    for (size_t r = 0; r < nrings[f]; off += sizes[f][r], ++r)
      for (size_t k = 0; k < sizes[f][r]; ++k) {
        size_t a = off + k, b = off + (k + 1) % sizes[f][r];
        K::Point_2 p(xy[f][2 * a], xy[f][2 * a + 1]), q(xy[f][2 * b], xy[f][2 * b + 1]);
        curves.push_back(Traits::Curve_2(Seg_traits::Curve_2(p, q), (int)f));
      }
  }
  return curves;
}

// The arrangement of the curves and the coverage of its faces (cover_faces), made again with the pinch cells
// when some are needed (their footprints aliased in alias).
std::vector<int> arrange(Arr &arr, std::vector<Traits::Curve_2> &curves, std::vector<double> &roofs,
                         std::vector<int> &alias) {
  CGAL::insert(arr, curves.begin(), curves.end());
  std::vector<int> fp = cover_faces(arr, roofs);
  if (add_pinch_cells(arr, fp, roofs, alias, curves)) {
    arr.clear();
    CGAL::insert(arr, curves.begin(), curves.end());
    fp = cover_faces(arr, roofs);
  }
  return fp;
}

// Numbers the vertices (their data); their coordinates rounded, (x, y) per vertex id.
std::vector<double> number_vertices(Arr &arr) {
  int nv = 0;
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) v->set_data(nv++);
  std::vector<double> xyv(2 * (size_t)nv);
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    xyv[2 * v->data()] = CGAL::to_double(v->point().x());
    xyv[2 * v->data() + 1] = CGAL::to_double(v->point().y());
  }
  return xyv;
}

// Whether a bounded face is covered by a footprint.
struct coverage {
  const std::vector<int> &fp;
  bool operator()(Arr::Face_const_handle f) const { return !f->is_unbounded() && fp[f->data().id] >= 0; }
};

// (vertex id, face id) -> the id of the vertex's copy for that face
typedef std::map<std::pair<int, int>, uint32_t> copies;

// Where covered cells meet around vertex v only in separate wedges (buildings touching at a corner), each
// wedge but the first gets its own copy of the vertex, 1 mm into the wedge (appended to xyv), so no shell
// pinches or touches.
void wedge_copies(Arr::Vertex_handle v, const coverage &covered, std::vector<double> &xyv, copies &remap) {
  std::vector<Arr::Halfedge_handle> hs;
  Arr::Halfedge_around_vertex_circulator c = v->incident_halfedges(), h = c;
  do hs.push_back(h);
  while (++h != c);
  size_t k = hs.size(), ncov = 0, start = k;
  for (size_t i = 0; i < k; ++i) {
    if (covered(hs[i]->face())) ++ncov;
    else if (start == k) start = i;
  }
  if (ncov < 2 || ncov == k) return;
  double px = xyv[2 * v->data()], py = xyv[2 * v->data() + 1], shortest = HUGE_VAL;
  std::vector<double> ang(k);
  for (size_t i = 0; i < k; ++i) {
    double dx = CGAL::to_double(hs[i]->source()->point().x()) - px, dy = CGAL::to_double(hs[i]->source()->point().y()) - py;
    ang[i] = std::atan2(dy, dx);
    shortest = std::min(shortest, std::hypot(dx, dy));
  }
  int run = 0;
  for (size_t n = 1; n <= k; ++n) { // sector i lies clockwise from edge i to edge i+1
    size_t i = (start + n) % k;
    if (!covered(hs[i]->face())) continue;
    size_t j = i;
    std::vector<int> faces;
    while (covered(hs[j % k]->face())) faces.push_back(hs[j % k]->face()->data().id), ++j;
    n += faces.size() - 1;
    if (run++ == 0) continue;
    double sweep = std::fmod(ang[i] - ang[j % k] + 4 * M_PI, 2 * M_PI);
    if (sweep <= 0) sweep = 2 * M_PI;
    double mid = ang[i] - 0.5 * sweep, d = std::min(1e-3, 0.01 * shortest);
    uint32_t id = (uint32_t)(xyv.size() / 2);
    xyv.push_back(px + d * std::cos(mid));
    xyv.push_back(py + d * std::sin(mid));
    for (int f : faces) remap[{v->data(), f}] = id;
  }
}

// The id a face uses for a vertex: its copy for that face, else its own.
struct vertex_ids {
  const copies &remap;
  uint32_t operator()(Arr::Vertex_const_handle v, int face) const {
    auto it = remap.find({v->data(), face});
    return it == remap.end() ? (uint32_t)v->data() : it->second;
  }
};

// What the overlay gives, before it is flattened into tbld_shim_overlay.
struct pieces {
  std::vector<std::vector<std::vector<uint32_t>>> rings; // per face: its rings, as vertex ids
  std::vector<uint32_t> tris;                            // the faces' CDTs, one after another
  std::vector<size_t> face_tri_count;
  std::vector<uint32_t> edges; // u, v per edge with a covered side
  std::vector<int32_t> sides;  // its left and right faces (-1: not covered)
  std::vector<int> up;         // union-find of the faces into blocks
};

// The rings and the exact CDT of every covered face.
void covered_faces(Arr &arr, const coverage &covered, const vertex_ids &vid, pieces &P) {
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
    if (!covered(f)) continue;
    int fid = f->data().id;
    auto ring = [&](Arr::Ccb_halfedge_circulator c) {
      std::vector<uint32_t> r;
      Arr::Ccb_halfedge_circulator h = c;
      do r.push_back(vid(h->source(), fid));
      while (++h != c);
      P.rings[fid].push_back(r);
    };
    ring(f->outer_ccb());
    for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) ring(*i);
    size_t before = P.tris.size();
    triangulate_face(f, P.tris, [&](Arr::Vertex_const_handle v) { return vid(v, fid); });
    P.face_tri_count[fid] = (P.tris.size() - before) / 3;
  }
}

// The edges with a covered side; covered faces across an edge join one block.
void covered_edges(Arr &arr, const std::vector<int> &fp, const vertex_ids &vid, pieces &P) {
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    Arr::Halfedge_handle h = e;
    int l = h->face()->is_unbounded() ? -1 : h->face()->data().id;
    int r = h->twin()->face()->is_unbounded() ? -1 : h->twin()->face()->data().id;
    bool cl = l >= 0 && fp[l] >= 0, cr = r >= 0 && fp[r] >= 0;
    if (cl && cr) {
      int a = find(P.up, l), b = find(P.up, r);
      if (a != b) P.up[a] = b;
    }
    if (!cl && !cr) continue;
    P.edges.push_back(vid(h->source(), cl ? l : r));
    P.edges.push_back(vid(h->target(), cl ? l : r));
    P.sides.push_back(cl ? l : -1);
    P.sides.push_back(cr ? r : -1);
  }
}

// The pieces into out's arrays: per face its footprint (through its alias), its block, rings and triangles.
void flatten(const pieces &P, const std::vector<int> &fp, const std::vector<int> &alias, tbld_shim_overlay *out) {
  const int nb = (int)fp.size();
  out->nf = (size_t)nb;
  out->face_fp = (int32_t *)tbld__malloc((size_t)nb + 1, sizeof(int32_t));
  out->face_block = (int32_t *)tbld__malloc((size_t)nb + 1, sizeof(int32_t));
  out->face_rings = (size_t *)tbld__calloc((size_t)nb + 2, sizeof(size_t));
  size_t nr = 0, nrv = 0;
  for (auto &fr : P.rings) {
    nr += fr.size();
    for (auto &r : fr) nrv += r.size();
  }
  out->ring_off = (size_t *)tbld__calloc(nr + 2, sizeof(size_t));
  out->ring_v = (uint32_t *)tbld__malloc(nrv + 1, sizeof(uint32_t));
  out->face_tris = (size_t *)tbld__calloc((size_t)nb + 2, sizeof(size_t));
  if (!out->face_fp || !out->face_block || !out->face_rings || !out->ring_off || !out->ring_v || !out->face_tris)
    throw std::bad_alloc();
  std::vector<int> up = P.up;
  std::map<int, int> block_ids;
  size_t ri = 0, vi = 0;
  for (int i = 0; i < nb; ++i) {
    out->face_fp[i] = fp[i] >= 0 ? alias[fp[i]] : -1;
    out->face_block[i] = -1;
    if (fp[i] >= 0) {
      int root = find(up, i);
      auto it = block_ids.find(root);
      if (it == block_ids.end()) it = block_ids.emplace(root, (int)block_ids.size()).first;
      out->face_block[i] = it->second;
    }
    for (auto &r : P.rings[i]) {
      for (uint32_t v : r) out->ring_v[vi++] = v;
      out->ring_off[++ri] = vi;
    }
    out->face_rings[i + 1] = ri;
    out->face_tris[i + 1] = out->face_tris[i] + P.face_tri_count[i];
  }
  out->nblocks = block_ids.size();
  out->ne = P.edges.size() / 2;
  out->tri = tbld_shim::copy_out(P.tris);
  out->edge_uv = tbld_shim::copy_out(P.edges), out->edge_lr = tbld_shim::copy_out(P.sides);
}

}  // namespace

extern "C" int tbld_shim_overlay_build(tbld_context *ctx, size_t nfp, const double *const *xy,
                                       const size_t *const *sizes, const size_t *nrings, const double *roof,
                                       tbld_shim_overlay *out) {
  std::memset(out, 0, sizeof *out);
  return tbld_shim::guard(ctx, "footprint overlay", [&] {
    std::vector<Traits::Curve_2> curves = ring_curves(nfp, xy, sizes, nrings);
    std::vector<double> roofs(roof, roof + nfp);
    std::vector<int> alias(nfp);
    for (size_t f = 0; f < nfp; ++f) alias[f] = (int)f;
    Arr arr;
    std::vector<int> fp = arrange(arr, curves, roofs, alias);
    std::vector<double> xyv = number_vertices(arr);
    coverage covered{fp};
    copies remap;
    for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) wedge_copies(v, covered, xyv, remap);
    vertex_ids vid{remap};
    out->nv = xyv.size() / 2;
    out->xy = tbld_shim::copy_out(xyv);
    pieces P;
    P.rings.resize(fp.size()), P.face_tri_count.assign(fp.size(), 0), P.up.resize(fp.size());
    for (size_t i = 0; i < fp.size(); ++i) P.up[i] = (int)i;
    covered_faces(arr, covered, vid, P);
    covered_edges(arr, fp, vid, P);
    flatten(P, fp, alias, out);
    return TBLD_OK;
  });
}

extern "C" void tbld_shim_overlay_free(tbld_shim_overlay *o) {
  std::free(o->xy), std::free(o->face_fp), std::free(o->face_block), std::free(o->face_rings);
  std::free(o->ring_off), std::free(o->ring_v), std::free(o->edge_uv), std::free(o->edge_lr);
  std::free(o->face_tris), std::free(o->tri);
  std::memset(o, 0, sizeof *o);
}
