// Nesting depth of the faces of a constrained triangulation: 0 outside, 1 inside an outer ring, 2 in a hole...
#ifndef TBLD_SHIM_NESTING_HPP
#define TBLD_SHIM_NESTING_HPP

#include <list>

namespace tbld_shim {

// Flood fill from the infinite face that crosses a constrained edge only to go one level deeper; the depth
// goes to f->info().nesting.
template <class CDT>
void mark_nesting(CDT &cdt) {
  typedef typename CDT::Face_handle Face_handle;
  typedef typename CDT::Edge Edge;
  std::list<Face_handle> queue{cdt.infinite_face()};
  cdt.infinite_face()->info().nesting = 0;
  std::list<Edge> border;
  int level = 0;
  while (!queue.empty() || !border.empty()) {
    while (!queue.empty()) {
      Face_handle f = queue.front();
      queue.pop_front();
      for (int i = 0; i < 3; ++i) {
        Face_handle n = f->neighbor(i);
        if (n->info().nesting != -1) continue;
        if (cdt.is_constrained(Edge(f, i))) border.push_back(Edge(f, i));
        else {
          n->info().nesting = level;
          queue.push_back(n);
        }
      }
    }
    ++level;
    for (const Edge &e : border) {
      Face_handle n = e.first->neighbor(e.second);
      if (n->info().nesting == -1) {
        n->info().nesting = level;
        queue.push_back(n);
      }
    }
    border.clear();
  }
}

}  // namespace tbld_shim

#endif
