// The bare CGAL constrained Delaunay triangulation of contour lines (points, segments and the bounding
// rectangle through every point on it), timed: the anchor of bench_contours.py. Reads the text contour
// format (docs/formats.md); prints "points segments seconds" (best of 7).
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef CGAL::Constrained_Delaunay_triangulation_2<K, CGAL::Default, CGAL::No_constraint_intersection_requiring_constructions_tag> CDT;

int main(int argc, char **argv) {
  if (argc < 2) return 2;
  std::ifstream in(argv[1]);
  std::vector<K::Point_2> pts;
  std::vector<std::pair<std::size_t, std::size_t>> seg;
  std::string line;
  std::size_t n = 0, first = 0;
  bool closed = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    if (line.compare(0, 8, "polyline") == 0) {
      std::string w, e, c;
      s >> w >> n >> e >> c;
      closed = c == "closed", first = pts.size();
      continue;
    }
    if (line.compare(0, 4, "spot") == 0) continue;
    double x, y;
    s >> x >> y;
    pts.emplace_back(x, y);
    if (pts.size() - first > 1) seg.emplace_back(pts.size() - 2, pts.size() - 1);
    if (pts.size() - first == n && closed) seg.emplace_back(pts.size() - 1, first);
  }
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (auto &p : pts) lo[0] = std::min(lo[0], p.x()), lo[1] = std::min(lo[1], p.y()), hi[0] = std::max(hi[0], p.x()), hi[1] = std::max(hi[1], p.y());
  if (argc >= 6) lo[0] = atof(argv[2]), lo[1] = atof(argv[3]), hi[0] = atof(argv[4]), hi[1] = atof(argv[5]);
  std::size_t ncontour = pts.size();
  pts.emplace_back(lo[0], lo[1]), pts.emplace_back(hi[0], lo[1]), pts.emplace_back(hi[0], hi[1]), pts.emplace_back(lo[0], hi[1]);
  double w = hi[0] - lo[0], h = hi[1] - lo[1];
  auto param = [&](const K::Point_2 &p) {
    if (p.y() == lo[1]) return p.x() - lo[0];
    if (p.x() == hi[0]) return w + p.y() - lo[1];
    if (p.y() == hi[1]) return w + h + hi[0] - p.x();
    return 2 * w + h + hi[1] - p.y();
  };
  std::vector<std::pair<double, std::size_t>> b;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const K::Point_2 &p = pts[i];
    if (p.x() == lo[0] || p.x() == hi[0] || p.y() == lo[1] || p.y() == hi[1]) b.emplace_back(param(p), i);
  }
  std::sort(b.begin(), b.end());
  for (std::size_t i = 0; i < b.size(); ++i)
    if (pts[b[i].second] != pts[b[(i + 1) % b.size()].second]) seg.emplace_back(b[i].second, b[(i + 1) % b.size()].second);
  double best = 1e300;
  std::size_t faces = 0;
  for (int run = 0; run < 7; ++run) {
    auto t0 = std::chrono::steady_clock::now();
    CDT cdt;
    cdt.insert_constraints(pts.begin(), pts.end(), seg.begin(), seg.end());
    double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, t);
    faces = cdt.number_of_faces();
  }
  std::printf("%zu %zu %zu %.4f\n", pts.size(), seg.size(), faces, best);
  (void)ncontour;
  return 0;
}
