// A 3D alpha wrap of a broken building mesh (self-intersecting or open parts): a closed, oriented 2-manifold
// without self-intersections, at about `offset` outside the input faces, then simplified by edge collapses
// that keep it near the input faces and make no face meet another.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polyhedral_envelope.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Polygon_mesh_processing/bbox.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Constrained_placement.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Count_stop_predicate.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>
#include <CGAL/alpha_wrap_3.h>

#include <array>
#include <vector>

#include "firewall.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 P;
typedef CGAL::Surface_mesh<P> Mesh;
typedef CGAL::Polyhedral_envelope<K> Envelope;
namespace SMS = CGAL::Surface_mesh_simplification;
namespace PMP = CGAL::Polygon_mesh_processing;

// A collapse is allowed when no face turns over and the new point and faces stay in the envelope of the input.
struct in_envelope {
  const Envelope *env;
  SMS::Bounded_normal_change_filter<> normals;
  template <class Profile>
  boost::optional<typename Profile::Point> operator()(const Profile &profile, boost::optional<typename Profile::Point> op) const {
    op = normals(profile, op);
    if (!op || !(*env)(*op)) return boost::none;
    const typename Profile::vertex_descriptor_vector link = profile.link();
    P pv = get(profile.vertex_point_map(), link.back());
    for (auto w : link) {
      P pw = get(profile.vertex_point_map(), w);
      if (!(*env)(*op, pv, pw)) return boost::none;
      pv = pw;
    }
    return op;
  }
};

typedef Mesh::Property_map<Mesh::Edge_index, bool> Fixed;

// m simplified by edge collapses within env, edges marked in fixed left alone; the boxes of the faces that
// then intersect each other (grown by grow) are added to bad. True when none do.
bool collapse(Mesh &m, const Envelope &env, Fixed fixed, double grow, std::vector<CGAL::Bbox_3> &bad) {
  SMS::Count_stop_predicate<Mesh> stop(0);
  SMS::Constrained_placement<SMS::LindstromTurk_placement<Mesh>, Fixed> place(fixed);
  in_envelope filter{&env, {}};
  SMS::edge_collapse(m, stop, CGAL::parameters::filter(filter).edge_is_constrained_map(fixed).get_placement(place));
  m.collect_garbage();
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  PMP::self_intersections(m, std::back_inserter(pairs));
  for (const auto &fp : pairs)
    for (Mesh::Face_index f : {fp.first, fp.second}) {
      CGAL::Bbox_3 b = PMP::face_bbox(f, m);
      bad.push_back(CGAL::Bbox_3(b.xmin() - grow, b.ymin() - grow, b.zmin() - grow, b.xmax() + grow, b.ymax() + grow,
                                 b.zmax() + grow));
    }
  return pairs.empty();
}

// Every edge of m with an end in one of the boxes bad is fixed.
void fix_near(const Mesh &m, const std::vector<CGAL::Bbox_3> &bad, Fixed fixed) {
  if (bad.empty()) return;
  typedef CGAL::Box_intersection_d::Box_with_handle_d<double, 3, std::size_t, CGAL::Box_intersection_d::ID_EXPLICIT> Box;
  std::vector<Box> vb, bb;
  for (Mesh::Vertex_index v : m.vertices()) vb.push_back(Box(m.point(v).bbox(), (std::size_t)v));
  for (std::size_t i = 0; i < bad.size(); ++i) bb.push_back(Box(bad[i], m.num_vertices() + i));
  std::vector<char> hit(m.num_vertices(), 0);
  CGAL::box_intersection_d(vb.begin(), vb.end(), bb.begin(), bb.end(), [&](const Box &a, const Box &) { hit[a.handle()] = 1; });
  for (Mesh::Edge_index e : m.edges()) fixed[e] = hit[m.vertex(e, 0)] || hit[m.vertex(e, 1)];
}

// The wrap m simplified within dist of the input faces: where collapses make faces meet, the wrap's edges there
// are left alone and the collapses made again from the wrap (three times at most, else m stays as wrapped).
void simplify(Mesh &m, const std::vector<P> &pts, const std::vector<std::array<std::size_t, 3>> &faces, double dist,
              double grow) {
  std::vector<Envelope::Vector3i> fi;
  for (const auto &f : faces) fi.push_back({(int)f[0], (int)f[1], (int)f[2]});
  Envelope env(pts, fi, dist);
  std::vector<CGAL::Bbox_3> bad;
  for (int round = 0; round < 4; ++round) {
    Mesh t = m;
    Fixed fixed = t.add_property_map<Mesh::Edge_index, bool>("e:fixed", false).first;
    fix_near(t, bad, fixed);
    if (collapse(t, env, fixed, grow, bad)) {
      t.remove_property_map(fixed);
      m = std::move(t);
      return;
    }
  }
}

}  // namespace

extern "C" int tbld_shim_alpha_wrap(tbld_context *ctx, const tbld_mesh *in, double alpha, double offset, double simplify_dist, double **xyz,
                                    size_t *nv, uint32_t **tri, size_t *nt) {
  *xyz = NULL, *tri = NULL, *nv = *nt = 0;
  return tbld_shim::guard(ctx, "alpha wrap", [&] {
    std::vector<P> pts;
    std::vector<std::array<std::size_t, 3>> faces;
    pts.reserve(in->nv);
    for (size_t v = 0; v < in->nv; ++v) pts.emplace_back(in->xyz[3 * v], in->xyz[3 * v + 1], in->xyz[3 * v + 2]);
    for (size_t f = 0; f < in->nt; ++f) {
      const uint32_t *t = in->tri + 3 * f;
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) faces.push_back({t[0], t[1], t[2]});
    }
    if (faces.empty()) throw tbld_shim::error{TBLD_EDEGENERATE, "no face to wrap"};
    Mesh m;
    CGAL::alpha_wrap_3(pts, faces, alpha, offset, m);
    if (simplify_dist > 0) simplify(m, pts, faces, simplify_dist, 0.5 * alpha);
    if (m.number_of_faces() == 0 || m.number_of_vertices() > UINT32_MAX)
      throw tbld_shim::error{TBLD_EDEGENERATE, "the wrap is empty"};
    *xyz = (double *)tbld__malloc(3 * m.number_of_vertices(), sizeof(double));
    *tri = (uint32_t *)tbld__malloc(3 * m.number_of_faces(), sizeof(uint32_t));
    if (!*xyz || !*tri) throw std::bad_alloc();
    std::vector<uint32_t> id(m.num_vertices());
    size_t k = 0;
    for (Mesh::Vertex_index v : m.vertices()) {
      const P &p = m.point(v);
      (*xyz)[3 * k] = p.x(), (*xyz)[3 * k + 1] = p.y(), (*xyz)[3 * k + 2] = p.z();
      id[v] = (uint32_t)k++;
    }
    *nv = k, k = 0;
    for (Mesh::Face_index f : m.faces()) {
      int c = 0;
      for (Mesh::Vertex_index v : CGAL::vertices_around_face(m.halfedge(f), m)) (*tri)[3 * k + c++] = id[v];
      if (c != 3) throw tbld_shim::error{TBLD_EINTERNAL, "the wrap has a face that is not a triangle"};
      ++k;
    }
    *nt = k;
    return TBLD_OK;
  });
}
