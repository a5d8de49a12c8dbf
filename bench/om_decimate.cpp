// om_decimate IN.off OUT.off FACES: OpenMesh's Decimater (quadric error, halfedge collapses) down to FACES
// triangles, in double precision; the comparison bench_simplify.py makes at equal face count. Prints the faces
// left and the decimation's time in seconds (initialize + decimate + garbage collection, in-process).
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

struct Traits : OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
};
typedef OpenMesh::TriMesh_ArrayKernelT<Traits> Mesh;

int main(int argc, char **argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: om_decimate IN.off OUT.off FACES\n");
    return 2;
  }
  FILE *f = std::fopen(argv[1], "r");
  char line[512];
  size_t nv = 0, nf = 0, ne = 0;
  int got = 0; // the magic line, comments, then the counts
  while (f && got < 2 && std::fgets(line, sizeof line, f))
    if (line[0] != '#' && ++got == 2 && std::sscanf(line, "%zu %zu %zu", &nv, &nf, &ne) != 3) got = 0;
  if (!f || got != 2) {
    std::fprintf(stderr, "om_decimate: cannot read %s\n", argv[1]);
    return 2;
  }
  Mesh m;
  std::vector<Mesh::VertexHandle> vh(nv);
  for (size_t i = 0; i < nv; ++i) {
    double x, y, z;
    if (std::fscanf(f, "%lf %lf %lf", &x, &y, &z) != 3) return 2;
    vh[i] = m.add_vertex(Mesh::Point(x, y, z));
  }
  for (size_t i = 0; i < nf; ++i) {
    unsigned k, a, b, c;
    if (std::fscanf(f, "%u %u %u %u", &k, &a, &b, &c) != 4 || k != 3) return 2;
    int ch;
    while ((ch = std::fgetc(f)) != '\n' && ch != EOF) {
    }
    m.add_face(vh[a], vh[b], vh[c]);
  }
  std::fclose(f);
  auto t0 = std::chrono::steady_clock::now();
  OpenMesh::Decimater::DecimaterT<Mesh> dec(m);
  OpenMesh::Decimater::ModQuadricT<Mesh>::Handle quadric;
  dec.add(quadric);
  dec.initialize();
  dec.decimate_to_faces(0, (size_t)std::atol(argv[3]));
  m.garbage_collection();
  double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  FILE *o = std::fopen(argv[2], "w");
  if (!o) return 2;
  std::fprintf(o, "OFF\n%zu %zu 0\n", m.n_vertices(), m.n_faces());
  for (auto v : m.vertices()) {
    const Mesh::Point &p = m.point(v);
    std::fprintf(o, "%.17g %.17g %.17g\n", p[0], p[1], p[2]);
  }
  for (auto fh : m.faces()) {
    std::fprintf(o, "3");
    for (auto v : m.fv_range(fh)) std::fprintf(o, " %d", v.idx());
    std::fprintf(o, "\n");
  }
  std::fclose(o);
  std::printf("%zu %.6f\n", m.n_faces(), secs);
  return 0;
}
