// Constrained Delaunay triangulation of a polygon with holes (the roofs and bases of buildings): the
// rings are constraints, the faces inside the outer ring and outside every hole are kept.
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <vector>

#include "firewall.hpp"
#include "nesting.hpp"
#include "shim.h"

namespace {

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
struct face_info {
  int nesting = -1;
};
typedef CGAL::Triangulation_vertex_base_with_info_2<uint32_t, K> Vb;
typedef CGAL::Triangulation_face_base_with_info_2<face_info, K> Fbi;
typedef CGAL::Constrained_triangulation_face_base_2<K, Fbi> Fb;
typedef CGAL::Triangulation_data_structure_2<Vb, Fb> Tds;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::No_constraint_intersection_tag> CDT;

}  // namespace

extern "C" int tbld_shim_polygon_cdt(tbld_context *ctx, const double *xy, const size_t *sizes, size_t nrings,
                                     uint32_t **tris, size_t *ntris) {
  *tris = NULL;
  *ntris = 0;
  return tbld_shim::guard(ctx, "polygon triangulation", [&] {
    CDT cdt;
    size_t base = 0;
    for (size_t r = 0; r < nrings; ++r) {
      std::vector<CDT::Vertex_handle> v;
      for (size_t i = 0; i < sizes[r]; ++i) {
        size_t before = cdt.number_of_vertices();
        CDT::Vertex_handle h = cdt.insert(K::Point_2(xy[2 * (base + i)], xy[2 * (base + i) + 1]));
        if (cdt.number_of_vertices() > before) h->info() = (uint32_t)(base + i);
        v.push_back(h);
      }
      for (size_t i = 0; i < v.size(); ++i)
        if (v[i] != v[(i + 1) % v.size()]) cdt.insert_constraint(v[i], v[(i + 1) % v.size()]);
      base += sizes[r];
    }
    (void)base; // a point given twice (a pinched overlay cell) keeps its first index
    tbld_shim::mark_nesting(cdt);
    std::vector<uint32_t> out;
    for (CDT::Finite_faces_iterator f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
      if (f->info().nesting % 2 == 1)
        for (int k = 0; k < 3; ++k) out.push_back(f->vertex(k)->info());
    *tris = (uint32_t *)tbld__malloc(out.size() ? out.size() : 1, sizeof(uint32_t));
    if (!*tris) throw std::bad_alloc();
    std::copy(out.begin(), out.end(), *tris);
    *ntris = out.size() / 3;
    return TBLD_OK;
  });
}
