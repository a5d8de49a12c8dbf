// Exact planar arrangement of tagged segments (CGAL Arrangement_2), read back as a DCEL, and the exact CDT of
// one of its faces: the adapter under the footprint overlay (buildings/overlay.c).
#include <CGAL/Arr_consolidated_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <cstdlib>
#include <cstring>
#include <vector>

#include "copy_out.hpp"
#include "firewall.hpp"
#include "nesting.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_exact_constructions_kernel K;
typedef CGAL::Arr_segment_traits_2<K> Seg_traits;
typedef CGAL::Arr_consolidated_curve_data_traits_2<Seg_traits, int> Traits;
typedef CGAL::Arr_extended_dcel<Traits, int, int, int> Dcel; // vertex, halfedge and face: their index
typedef CGAL::Arrangement_2<Traits, Dcel> Arr;

typedef CGAL::Triangulation_vertex_base_with_info_2<int, K> Cvb;
struct cface {
  int nesting = -1;
};
typedef CGAL::Triangulation_face_base_with_info_2<cface, K> Cfbi;
typedef CGAL::Constrained_triangulation_face_base_2<K, Cfbi> Cfb;
typedef CGAL::Triangulation_data_structure_2<Cvb, Cfb> Ctds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Ctds, CGAL::No_constraint_intersection_tag> CDT;

// The point at t along v->w: its rounding when that still lies on the segment (an axis-parallel one, say),
// so the arrangement sees plain doubles, else the exact point.
K::Point_2 on_segment(const K::Point_2 &v, const K::Point_2 &w, double t) {
  K::Point_2 exact = v + (w - v) * K::FT(t), rounded(CGAL::to_double(exact.x()), CGAL::to_double(exact.y()));
  return CGAL::collinear(v, rounded, w) && CGAL::collinear_are_strictly_ordered_along_line(v, rounded, w) ? rounded
                                                                                                      : exact;
}

// The halfedge indices: 2e for the edge iterator's own halfedge, 2e + 1 for its twin.
void number_halfedges(Arr &arr) {
  int e = 0;
  for (auto h = arr.edges_begin(); h != arr.edges_end(); ++h, ++e) h->set_data(2 * e), h->twin()->set_data(2 * e + 1);
}

}  // namespace

struct tbld_shim_arr {
  std::vector<Traits::Curve_2> curves;
  Arr arr;
  std::vector<Arr::Vertex_handle> verts;
  std::vector<Arr::Face_handle> faces;
};

namespace {

// The DCEL of a's arrangement, numbered in CGAL's iteration orders.
void read_dcel(tbld_shim_arr *a, tbld_shim_dcel *out) {
  Arr &arr = a->arr;
  a->verts.clear(), a->faces.clear();
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) v->set_data((int)a->verts.size()), a->verts.push_back(v);
  for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data((int)a->faces.size()), a->faces.push_back(f);
  number_halfedges(arr);
  std::vector<double> xy;
  std::vector<size_t> voff{0};
  std::vector<uint32_t> vhalf;
  for (Arr::Vertex_handle v : a->verts) {
    xy.push_back(CGAL::to_double(v->point().x()));
    xy.push_back(CGAL::to_double(v->point().y()));
    if (!v->is_isolated()) {
      Arr::Halfedge_around_vertex_circulator c = v->incident_halfedges(), h = c;
      do vhalf.push_back((uint32_t)h->data());
      while (++h != c);
    }
    voff.push_back(vhalf.size());
  }
  size_t nh = 2 * arr.number_of_edges();
  std::vector<uint32_t> target(nh), next(nh), face(nh);
  std::vector<size_t> toff{0};
  std::vector<int32_t> tags;
  for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
    for (Arr::Halfedge_handle h : {Arr::Halfedge_handle(e), Arr::Halfedge_handle(e->twin())}) {
      target[h->data()] = (uint32_t)h->target()->data();
      next[h->data()] = (uint32_t)h->next()->data();
      face[h->data()] = (uint32_t)h->face()->data();
    }
    for (int t : e->curve().data()) tags.push_back(t);
    toff.push_back(tags.size());
  }
  std::vector<uint32_t> outer, inner;
  std::vector<size_t> ioff{0};
  for (Arr::Face_handle f : a->faces) {
    outer.push_back(f->is_unbounded() ? UINT32_MAX : (uint32_t)f->outer_ccb()->data());
    for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) inner.push_back((uint32_t)(*i)->data());
    ioff.push_back(inner.size());
    if (f->is_unbounded()) out->unbounded = f->data();
  }
  out->nv = a->verts.size(), out->ne = arr.number_of_edges(), out->nf = a->faces.size();
  out->xy = tbld_shim::copy_out(xy), out->vhalf_off = tbld_shim::copy_out(voff), out->vhalf = tbld_shim::copy_out(vhalf);
  out->htarget = tbld_shim::copy_out(target), out->hnext = tbld_shim::copy_out(next), out->hface = tbld_shim::copy_out(face);
  out->tag_off = tbld_shim::copy_out(toff), out->tags = tbld_shim::copy_out(tags);
  out->fouter = tbld_shim::copy_out(outer), out->finner_off = tbld_shim::copy_out(ioff);
  out->finner = tbld_shim::copy_out(inner);
}

}  // namespace

extern "C" tbld_shim_arr *tbld_shim_arr_new(void) {
  try {
    return new tbld_shim_arr;
  } catch (...) {
    return nullptr;
  }
}

extern "C" void tbld_shim_arr_free(tbld_shim_arr *a) {
  delete a;
}

extern "C" int tbld_shim_arr_add_ring(tbld_context *ctx, tbld_shim_arr *a, size_t n, const tbld_shim_arr_point *p,
                                      int32_t tag) {
  return tbld_shim::guard(ctx, "footprint overlay", [&] {
    std::vector<K::Point_2> ring;
    ring.reserve(n);
    for (size_t i = 0; i < n; ++i) {
      if (p[i].from < 0) ring.push_back(K::Point_2(p[i].x, p[i].y));
      else if ((size_t)p[i].from < a->verts.size() && (size_t)p[i].to < a->verts.size())
        ring.push_back(on_segment(a->verts[p[i].from]->point(), a->verts[p[i].to]->point(), p[i].t));
      else throw tbld_shim::error{TBLD_EINTERNAL, "a ring point on a vertex the arrangement does not have"};
    }
    for (size_t i = 0; i < n; ++i)
      a->curves.push_back(Traits::Curve_2(Seg_traits::Curve_2(ring[i], ring[(i + 1) % n]), (int)tag));
    return TBLD_OK;
  });
}

extern "C" int tbld_shim_arr_build(tbld_context *ctx, tbld_shim_arr *a, tbld_shim_dcel *out) {
  std::memset(out, 0, sizeof *out);
  return tbld_shim::guard(ctx, "footprint overlay", [&] {
    a->arr.clear();
    CGAL::insert(a->arr, a->curves.begin(), a->curves.end());
    read_dcel(a, out);
    return TBLD_OK;
  });
}

extern "C" int tbld_shim_arr_face_cdt(tbld_context *ctx, const tbld_shim_arr *a, uint32_t face, uint32_t **tri,
                                      size_t *ntri) {
  *tri = nullptr, *ntri = 0;
  return tbld_shim::guard(ctx, "footprint overlay", [&] {
    if (face >= a->faces.size() || a->faces[face]->is_unbounded())
      throw tbld_shim::error{TBLD_EINTERNAL, "no such bounded face"};
    Arr::Face_const_handle f = a->faces[face];
    CDT cdt;
    auto ring = [&](Arr::Ccb_halfedge_const_circulator c) {
      Arr::Ccb_halfedge_const_circulator h = c;
      do {
        CDT::Vertex_handle s = cdt.insert(h->source()->point()), t = cdt.insert(h->target()->point());
        s->info() = h->source()->data();
        t->info() = h->target()->data();
        cdt.insert_constraint(s, t);
      } while (++h != c);
    };
    ring(f->outer_ccb());
    for (auto i = f->inner_ccbs_begin(); i != f->inner_ccbs_end(); ++i) ring(*i);
    tbld_shim::mark_nesting(cdt);
    std::vector<uint32_t> out;
    for (auto t = cdt.finite_faces_begin(); t != cdt.finite_faces_end(); ++t)
      if (t->info().nesting % 2 == 1)
        for (int k = 0; k < 3; ++k) out.push_back((uint32_t)t->vertex(k)->info());
    *tri = tbld_shim::copy_out(out);
    *ntri = out.size() / 3;
    return TBLD_OK;
  });
}

extern "C" void tbld_shim_dcel_free(tbld_shim_dcel *d) {
  std::free(d->xy), std::free(d->vhalf_off), std::free(d->vhalf), std::free(d->htarget), std::free(d->hnext);
  std::free(d->hface), std::free(d->tag_off), std::free(d->tags), std::free(d->fouter), std::free(d->finner_off);
  std::free(d->finner);
  std::memset(d, 0, sizeof *d);
}
