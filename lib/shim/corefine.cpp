// Corefinement of two triangle meshes (CGAL PMP::corefine, exact predicates): both are cut along their
// intersection curves, which become edges of both with the very same vertices; each output face keeps the
// index of the input face it came from, and the intersection edges are listed.
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Surface_mesh<K::Point_3> Mesh;
typedef boost::graph_traits<Mesh>::face_descriptor face_d;
namespace PMP = CGAL::Polygon_mesh_processing;

// The new points' coordinates rounded from their exact values, on this thread while it lives. CGAL rounds a
// lazy exact number from its interval when that is narrow enough, and the interval is narrower once some
// predicate needed the exact value: which depends on the order CGAL visits the faces in, which follows
// memory addresses, and so the thread and the run. Rounded from the exact value, a point is the same bits
// every time.
struct exact_rounding {
  typedef CGAL::Exact_predicates_exact_constructions_kernel::FT FT;
  double was = FT::get_relative_precision_of_to_double();
  exact_rounding() { FT::set_relative_precision_of_to_double(1e-300); }
  ~exact_rounding() { FT::set_relative_precision_of_to_double(was); }
};

// Sub-faces inherit their parent's input index.
struct origin_visitor : PMP::Corefinement::Default_visitor<Mesh> {
  Mesh *m[2];
  Mesh::Property_map<face_d, int> id[2];
  int parent = -1;
  void before_subface_creations(face_d f, Mesh &tm) { parent = id[&tm == m[1]][f]; }
  void after_subface_created(face_d f, Mesh &tm) { id[&tm == m[1]][f] = parent; }
};

void build(Mesh &m, const tbld_mesh *in) {
  std::vector<Mesh::Vertex_index> v(in->nv);
  for (size_t i = 0; i < in->nv; ++i) v[i] = m.add_vertex(K::Point_3(in->xyz[3 * i], in->xyz[3 * i + 1], in->xyz[3 * i + 2]));
  for (size_t f = 0; f < in->nt; ++f)
    if (m.add_face(v[in->tri[3 * f]], v[in->tri[3 * f + 1]], v[in->tri[3 * f + 2]]) == Mesh::null_face())
      throw tbld_shim::error{TBLD_ENONMANIFOLD, "a face cannot be added: the mesh is not an oriented 2-manifold"};
}

// The corefined mesh in a canonical order, so the result does not depend on CGAL's internal order (which
// follows memory addresses, and so the thread a batch ran on): the input's nin vertices first as they were,
// the new ones by coordinates; faces by their input face, then by their corners (smallest first, the
// orientation kept); cut edges by their ends.
void export_mesh(const Mesh &m, size_t nin, Mesh::Property_map<face_d, int> id,
                 Mesh::Property_map<Mesh::Edge_index, bool> cut, tbld_shim_corefined *out) {
  std::vector<Mesh::Vertex_index> vs(m.vertices().begin(), m.vertices().end());
  auto less_pt = [&](Mesh::Vertex_index a, Mesh::Vertex_index b) {
    const K::Point_3 &p = m.point(a), &q = m.point(b);
    if (p.x() != q.x()) return p.x() < q.x();
    if (p.y() != q.y()) return p.y() < q.y();
    if (p.z() != q.z()) return p.z() < q.z();
    return a < b;
  };
  std::sort(vs.begin() + (std::ptrdiff_t)std::min(nin, vs.size()), vs.end(), less_pt);
  std::vector<uint32_t> index(m.number_of_vertices() + m.number_of_removed_vertices(), UINT32_MAX);
  for (size_t k = 0; k < vs.size(); ++k) index[vs[k]] = (uint32_t)k;
  size_t nv = vs.size(), nt = m.number_of_faces(), ncut = 0;
  for (auto e : m.edges()) ncut += cut[e];
  out->nv = nv, out->nt = nt, out->ncut = ncut;
  out->xyz = (double *)tbld__malloc(3 * nv + 1, sizeof(double));
  out->tri = (uint32_t *)tbld__malloc(3 * nt + 1, sizeof(uint32_t));
  out->origin = (uint32_t *)tbld__malloc(nt + 1, sizeof(uint32_t));
  out->cut = (uint32_t *)tbld__malloc(2 * ncut + 1, sizeof(uint32_t));
  if (!out->xyz || !out->tri || !out->origin || !out->cut) throw std::bad_alloc();
  for (size_t k = 0; k < nv; ++k) {
    const K::Point_3 &p = m.point(vs[k]);
    out->xyz[3 * k] = p.x(), out->xyz[3 * k + 1] = p.y(), out->xyz[3 * k + 2] = p.z();
  }
  std::vector<std::array<uint32_t, 4>> faces; // origin, then the corners from the smallest
  faces.reserve(nt);
  for (auto f : m.faces()) {
    std::array<uint32_t, 3> c;
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) c[k++] = index[m.target(h)];
    int r = c[0] < c[1] ? (c[0] < c[2] ? 0 : 2) : (c[1] < c[2] ? 1 : 2);
    faces.push_back({(uint32_t)id[f], c[r], c[(r + 1) % 3], c[(r + 2) % 3]});
  }
  std::sort(faces.begin(), faces.end());
  for (size_t t = 0; t < nt; ++t) {
    out->origin[t] = faces[t][0];
    for (int k = 0; k < 3; ++k) out->tri[3 * t + k] = faces[t][k + 1];
  }
  std::vector<std::pair<uint32_t, uint32_t>> cuts;
  cuts.reserve(ncut);
  for (auto e : m.edges())
    if (cut[e]) {
      uint32_t a = index[m.vertex(e, 0)], b = index[m.vertex(e, 1)];
      cuts.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(cuts.begin(), cuts.end());
  for (size_t c = 0; c < ncut; ++c) out->cut[2 * c] = cuts[c].first, out->cut[2 * c + 1] = cuts[c].second;
}

}  // namespace

extern "C" int tbld_shim_corefine(tbld_context *ctx, const tbld_mesh *a, const tbld_mesh *b, tbld_shim_corefined *out) {
  std::memset(out, 0, 2 * sizeof *out);
  return tbld_shim::guard(ctx, "corefinement", [&] {
    Mesh m[2];
    build(m[0], a);
    build(m[1], b);
    origin_visitor vis;
    Mesh::Property_map<Mesh::Edge_index, bool> cut[2];
    for (int k = 0; k < 2; ++k) {
      vis.m[k] = &m[k];
      vis.id[k] = m[k].add_property_map<face_d, int>("f:origin", -1).first;
      int i = 0;
      for (auto f : m[k].faces()) vis.id[k][f] = i++;
      cut[k] = m[k].add_property_map<Mesh::Edge_index, bool>("e:cut", false).first;
    }
    exact_rounding rounding;
    try {
      PMP::corefine(m[0], m[1],
                    CGAL::parameters::visitor(vis).edge_is_constrained_map(cut[0]).throw_on_self_intersection(true),
                    CGAL::parameters::edge_is_constrained_map(cut[1]));
    } catch (const PMP::Corefinement::Self_intersection_exception &) {
      throw tbld_shim::error{TBLD_ESELFINTERSECT, "an input intersects itself"};
    }
    for (int k = 0; k < 2; ++k) export_mesh(m[k], k ? b->nv : a->nv, vis.id[k], cut[k], out + k);
    return TBLD_OK;
  });
}

extern "C" void tbld_shim_corefined_free(tbld_shim_corefined *c) {
  std::free(c->xyz), std::free(c->tri), std::free(c->origin), std::free(c->cut);
  std::memset(c, 0, sizeof *c);
}
