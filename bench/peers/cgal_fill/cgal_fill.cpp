// CGAL peer of the fidelity benchmark: fills the chosen holes of a mesh with
// CGAL::Polygon_mesh_processing::triangulate_refine_and_fair_hole and writes the new vertices.
//
// usage: cgal_fill MESH.off HOLES.txt OUT.ply STATS.json
//   MESH.off   the mesh with the holes removed (polygon soup; repaired and oriented on read)
//   HOLES.txt  one hole per line: "id cx cy cz radius"; a border cycle is filled when the
//              centroid of its vertices lies within radius of the centre (nearest centre wins),
//              so a scan's own border and holes are left alone
//   OUT.ply    the new vertices, binary PLY: float x y z, int hole_id
//   STATS.json {"stages": [{"name", "seconds"}], "seconds_total", "peak_rss_mb", "holes": [...]}
// Parameters are CGAL's defaults (cotangent fairing weights, density control factor sqrt(2),
// fairing continuity 1, Delaunay-based triangulation), which are the documented recommended ones.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/IO/polygon_mesh_io.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/version.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Clock = std::chrono::steady_clock;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Hole {
  int id;
  double c[3];
  double r;
};

struct Stage {
  std::string name;
  double seconds;
};

static double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

int main(int argc, char** argv) {
  if (argc != 5) {
    std::cerr << "usage: cgal_fill MESH.off HOLES.txt OUT.ply STATS.json\n";
    return 2;
  }
  std::vector<Stage> stages;
  auto t0 = Clock::now();
  Mesh mesh;
  if (!PMP::IO::read_polygon_mesh(argv[1], mesh)) {
    std::cerr << argv[1] << ": cannot read mesh\n";
    return 1;
  }
  std::vector<Hole> holes;
  {
    std::ifstream in(argv[2]);
    Hole h;
    while (in >> h.id >> h.c[0] >> h.c[1] >> h.c[2] >> h.r)
      holes.push_back(h);
  }
  stages.push_back({"read", since(t0)});

  t0 = Clock::now();
  std::vector<Mesh::Halfedge_index> cycles;
  PMP::extract_boundary_cycles(mesh, std::back_inserter(cycles));
  std::vector<std::pair<Mesh::Halfedge_index, int>> chosen;
  for (auto h : cycles) {
    double c[3] = {0, 0, 0};
    int n = 0;
    for (auto hh : CGAL::halfedges_around_face(h, mesh)) {
      const Point& p = mesh.point(mesh.target(hh));
      c[0] += p.x(), c[1] += p.y(), c[2] += p.z(), ++n;
    }
    int best = -1;
    double best_d = 1e300;
    for (size_t i = 0; i < holes.size(); ++i) {
      double d2 = 0;
      for (int k = 0; k < 3; ++k)
        d2 += (c[k] / n - holes[i].c[k]) * (c[k] / n - holes[i].c[k]);
      if (d2 < holes[i].r * holes[i].r && d2 < best_d) best = int(i), best_d = d2;
    }
    if (best >= 0) chosen.push_back({h, holes[best].id});
  }
  stages.push_back({"find_cycles", since(t0)});

  std::vector<std::array<float, 3>> out_p;
  std::vector<int32_t> out_id;
  std::ostringstream hole_log;
  for (size_t i = 0; i < chosen.size(); ++i) {
    t0 = Clock::now();
    std::vector<Mesh::Face_index> faces;
    std::vector<Mesh::Vertex_index> verts;
    bool ok = std::get<0>(PMP::triangulate_refine_and_fair_hole(
        mesh, chosen[i].first, std::back_inserter(faces), std::back_inserter(verts)));
    double sec = since(t0);
    for (auto v : verts) {
      const Point& p = mesh.point(v);
      out_p.push_back({float(p.x()), float(p.y()), float(p.z())});
      out_id.push_back(chosen[i].second);
    }
    stages.push_back({"fill_hole_" + std::to_string(chosen[i].second), sec});
    hole_log << (i ? "," : "") << "{\"id\":" << chosen[i].second
             << ",\"fair_ok\":" << (ok ? "true" : "false") << ",\"faces\":" << faces.size()
             << ",\"vertices\":" << verts.size() << "}";
  }

  t0 = Clock::now();
  {
    std::ofstream out(argv[3], std::ios::binary);
    out << "ply\nformat binary_little_endian 1.0\ncomment cgal triangulate_refine_and_fair_hole "
           "peer\n"
        << "element vertex " << out_p.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nproperty int "
           "hole_id\nend_header\n";
    for (size_t i = 0; i < out_p.size(); ++i) {
      out.write(reinterpret_cast<const char*>(out_p[i].data()), 12);
      out.write(reinterpret_cast<const char*>(&out_id[i]), 4);
    }
  }
  stages.push_back({"write", since(t0)});

  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  double total = 0;
  std::ofstream js(argv[4]);
  js << "{\"version\":\"CGAL " << CGAL_VERSION_STR << "\",\"stages\":[";
  for (size_t i = 0; i < stages.size(); ++i) {
    total += stages[i].seconds;
    js << (i ? "," : "") << "{\"name\":\"" << stages[i].name
       << "\",\"seconds\":" << stages[i].seconds << "}";
  }
  js << "],\"seconds_total\":" << total << ",\"peak_rss_mb\":" << ru.ru_maxrss / 1024.0
     << ",\"cycles\":" << cycles.size() << ",\"holes\":[" << hole_log.str() << "]}\n";
  return 0;
}
