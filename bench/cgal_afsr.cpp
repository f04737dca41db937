// CGAL's advancing front surface reconstruction with its defaults, for bench/compare.sh.
//   cgal_afsr IN.ply OUT.ply
// Reads the points (CGAL::IO::read_points), runs CGAL::advancing_front_surface_reconstruction
// with default parameters, writes a binary PLY whose vertices are the input points in input
// order, and prints one JSON line {"points", "faces", "read_s", "reconstruct_s", "write_s"}.
#include <CGAL/Advancing_front_surface_reconstruction.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/read_points.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <vector>

typedef CGAL::Exact_predicates_inexact_constructions_kernel K;
typedef K::Point_3 Point_3;
typedef std::array<std::size_t, 3> Facet;

static double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: cgal_afsr IN.ply OUT.ply\n";
    return 2;
  }
  auto t0 = std::chrono::steady_clock::now();
  std::vector<Point_3> points;
  if (!CGAL::IO::read_points(argv[1], std::back_inserter(points)) || points.size() < 3) {
    std::cerr << "cgal_afsr: cannot read points from " << argv[1] << "\n";
    return 1;
  }
  double read_s = since(t0);

  auto t1 = std::chrono::steady_clock::now();
  std::vector<Facet> facets;
  CGAL::advancing_front_surface_reconstruction(points.begin(), points.end(),
                                               std::back_inserter(facets));
  double rec_s = since(t1);

  auto t2 = std::chrono::steady_clock::now();
  std::ofstream out(argv[2], std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\ncomment CGAL advancing front (defaults)\n"
      << "element vertex " << points.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << facets.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Point_3& p : points) {
    float xyz[3] = {float(p.x()), float(p.y()), float(p.z())};
    out.write(reinterpret_cast<const char*>(xyz), sizeof xyz);
  }
  for (const Facet& f : facets) {
    unsigned char three = 3;
    int idx[3] = {int(f[0]), int(f[1]), int(f[2])};
    out.write(reinterpret_cast<const char*>(&three), 1);
    out.write(reinterpret_cast<const char*>(idx), sizeof idx);
  }
  out.close();
  if (!out) {
    std::cerr << "cgal_afsr: cannot write " << argv[2] << "\n";
    return 1;
  }
  std::printf("{\"points\": %zu, \"faces\": %zu, \"read_s\": %.6f, \"reconstruct_s\": %.6f, \"write_s\": %.6f}\n",
              points.size(), facets.size(), read_s, rec_s, since(t2));
  return 0;
}
