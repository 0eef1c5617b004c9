// Acceptance measurements of hole detection (issue 3): punched holes on the closed models with
// and without noise, zero holes on the complete models, the real holes of the scans, orientation
// against the mesh normals, and timings. Prints one line per case.
//
//   detect_eval [DATA_DIR] [--dump DIR] [--only NAME]
//
// --dump writes each punched cloud (x y z, binary PLY) and its ground truth (centre, radius per
// hole) to DIR for the Open3D comparison script (bench/detect/open3d_boundary.py).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>

#include "scanmend/detect/detect_holes.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/io/ply.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"

using namespace scanmend;
namespace fs = std::filesystem;

namespace {

struct TrueHole {
  Vec3f center;
  float radius;
  std::vector<Vec3f> removed;
};

float mean_nn(const std::vector<Vec3f>& pts) {
  const KdTree tree(pts);
  return estimate_spacing(tree).mean_nn;
}

// Punches `count` ball holes of radius 2–7 % of the diagonal, centred on points, far apart,
// keeping only disc-like ones (removed patch nearly flat and in one piece).
std::vector<TrueHole> punch(PointCloud& cloud, int count, std::uint32_t seed) {
  const auto box = bounding_box(cloud);
  const float diag = box.diagonal().norm();
  std::mt19937 rng(seed);
  std::vector<TrueHole> holes;
  for (int attempt = 0; attempt < 4000 && int(holes.size()) < count; ++attempt) {
    const Vec3f c = cloud.positions[rng() % cloud.size()];
    const float r = diag * (0.02f + 0.05f * float(rng() % 1000) / 1000.0f);
    bool far = true;
    for (const auto& h : holes)
      far = far && (h.center - c).norm() > 2.5f * (h.radius + r);
    if (!far) continue;
    std::vector<Index> inside;
    for (Index i = 0; i < cloud.size(); ++i)
      if ((cloud.positions[i] - c).norm() < r) inside.push_back(i);
    if (inside.size() < 30) continue;
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (Index i : inside)
      mean += cloud.positions[i].cast<double>();
    mean /= double(inside.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (Index i : inside) {
      const Eigen::Vector3d d = cloud.positions[i].cast<double>() - mean;
      cov += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
    const auto ev = es.eigenvalues();
    if (ev[0] / ev.sum() > 0.03) continue;  // not disc-like
    // One piece: the removed points are connected at 3 spacings.
    std::vector<Vec3f> sub;
    for (Index i : inside)
      sub.push_back(cloud.positions[i]);
    const KdTree st(sub);
    const float s = estimate_spacing(st).median_kth;
    std::vector<char> seen(sub.size(), 0);
    std::vector<Index> stack{0};
    seen[0] = 1;
    std::size_t reached = 1;
    std::vector<Neighbor> nb;
    while (!stack.empty()) {
      const Index u = stack.back();
      stack.pop_back();
      st.radius(sub[u], 3 * s, nb);
      for (auto& q : nb)
        if (!seen[q.index]) {
          seen[q.index] = 1;
          ++reached;
          stack.push_back(q.index);
        }
    }
    if (reached != sub.size()) continue;
    TrueHole th{c, r, sub};
    std::vector<char> drop(cloud.size(), 0);
    for (Index i : inside)
      drop[i] = 1;
    std::vector<Index> keep;
    for (Index i = 0; i < cloud.size(); ++i)
      if (!drop[i]) keep.push_back(i);
    cloud = select_points(cloud, keep);
    holes.push_back(std::move(th));
  }
  return holes;
}

struct Scores {
  int true_holes = 0, detected = 0, matched = 0;
  double bprec = 0, brec = 0;
};

Scores score(const PointCloud& cloud, const std::vector<TrueHole>& truth,
             const HoleDetectionResult& res, float s) {
  Scores sc;
  sc.true_holes = int(truth.size());
  sc.detected = int(res.holes.size());
  std::vector<char> used(res.holes.size(), 0);
  for (const auto& t : truth) {
    int best = -1;
    float bd = 0.5f * t.radius;
    for (std::size_t i = 0; i < res.holes.size(); ++i) {
      const float d = (res.holes[i].center - t.center).norm();
      if (!used[i] && d <= bd) {
        bd = d;
        best = int(i);
      }
    }
    if (best >= 0) {
      used[std::size_t(best)] = 1;
      ++sc.matched;
    } else if (std::getenv("DETECT_VERBOSE")) {
      // Why a true hole was missed: how much of its rim passed the open-fan test.
      const KdTree rt(t.removed);
      std::size_t rim = 0, flagged = 0;
      for (Index i = 0; i < cloud.size(); ++i)
        if (std::sqrt(rt.nearest(cloud.positions[i]).sq_distance) <= 1.5f * s) {
          ++rim;
          flagged += res.boundary_flags[i] ? 1 : 0;
        }
      std::printf("   missed r %.4f: rim %zu flagged %.2f\n", t.radius, rim,
                  rim ? double(flagged) / double(rim) : 0.0);
    }
  }
  // Boundary: removed points of all holes; the true rim is the kept points within 1.5 s of a
  // removed point; a detected point is correct within 2 s of a removed point.
  std::vector<Vec3f> removed;
  for (const auto& t : truth)
    removed.insert(removed.end(), t.removed.begin(), t.removed.end());
  if (removed.empty()) return sc;
  const KdTree rt(removed);
  std::vector<Index> detected;
  for (const auto& h : res.holes)
    detected.insert(detected.end(), h.boundary.begin(), h.boundary.end());
  std::size_t good = 0;
  for (Index i : detected)
    if (std::sqrt(rt.nearest(cloud.positions[i]).sq_distance) <= 2 * s) ++good;
  if (std::getenv("DETECT_VERBOSE"))
    for (const auto& h : res.holes) {
      std::vector<float> d;
      for (Index i : h.boundary)
        d.push_back(std::sqrt(rt.nearest(cloud.positions[i]).sq_distance) / s);
      std::sort(d.begin(), d.end());
      std::printf(
          "   hole boundary %zu pts, distance to removed / s: median %.2f p75 %.2f p90 %.2f max "
          "%.2f\n",
          d.size(), d[d.size() / 2], d[d.size() * 3 / 4], d[d.size() * 9 / 10], d.back());
    }
  sc.bprec = detected.empty() ? 0 : double(good) / double(detected.size());
  std::vector<Vec3f> dpts;
  for (Index i : detected)
    dpts.push_back(cloud.positions[i]);
  std::size_t rim = 0, hit = 0;
  if (!dpts.empty()) {
    const KdTree dt(dpts);
    for (Index i = 0; i < cloud.size(); ++i) {
      if (std::sqrt(rt.nearest(cloud.positions[i]).sq_distance) > 1.5f * s) continue;
      ++rim;
      if (std::sqrt(dt.nearest(cloud.positions[i]).sq_distance) <= 2 * s) ++hit;
    }
  }
  sc.brec = rim ? double(hit) / double(rim) : 0;
  return sc;
}

void add_noise(PointCloud& cloud, float sigma, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<float> g(0.0f, sigma);
  for (auto& p : cloud.positions)
    p += Vec3f(g(rng), g(rng), g(rng));
}

// Per-vertex normals from the mesh faces (area weighted), the reference orientation.
std::vector<Vec3f> mesh_normals(const PointCloud& cloud) {
  std::vector<Vec3f> nrm(cloud.size(), Vec3f::Zero());
  for (const auto& t : cloud.triangles) {
    const Vec3f f = (cloud.positions[t[1]] - cloud.positions[t[0]])
                        .cross(cloud.positions[t[2]] - cloud.positions[t[0]]);
    for (Index v : t)
      nrm[v] += f;
  }
  return nrm;
}

double agreement(const std::vector<Vec3f>& a, const std::vector<Vec3f>& ref) {
  std::size_t ok = 0, total = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (ref[i].squaredNorm() == 0 || a[i].squaredNorm() == 0) continue;
    ++total;
    if (a[i].dot(ref[i]) > 0) ++ok;
  }
  return total ? double(ok) / double(total) : 0;
}

// The real holes of a scan given as a mesh: loops of boundary edges (edges of one triangle),
// one vertex list per connected loop, largest first (on an open scan, the outer border).
std::vector<std::vector<Index>> mesh_boundary_loops(const PointCloud& cloud) {
  std::vector<std::pair<std::uint64_t, int>> edges;
  for (const auto& t : cloud.triangles)
    for (int e = 0; e < 3; ++e) {
      const Index a = t[std::size_t(e)], b = t[std::size_t((e + 1) % 3)];
      edges.emplace_back((std::uint64_t(std::min(a, b)) << 32) | std::max(a, b), 1);
    }
  std::sort(edges.begin(), edges.end());
  std::vector<Index> parent(cloud.size());
  for (Index i = 0; i < cloud.size(); ++i)
    parent[i] = i;
  auto find = [&](Index x) {
    while (parent[x] != x)
      x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> on(cloud.size(), 0);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && edges[j].first == edges[i].first)
      ++j;
    if (j - i == 1) {
      const Index a = Index(edges[i].first >> 32), b = Index(edges[i].first & 0xffffffffu);
      on[a] = on[b] = 1;
      parent[find(a)] = find(b);
    }
    i = j;
  }
  std::vector<std::vector<Index>> loops;
  std::vector<int> id(cloud.size(), -1);
  for (Index i = 0; i < cloud.size(); ++i) {
    if (!on[i]) continue;
    const Index r = find(i);
    if (id[r] < 0) {
      id[r] = int(loops.size());
      loops.emplace_back();
    }
    loops[std::size_t(id[r])].push_back(i);
  }
  std::sort(loops.begin(), loops.end(),
            [](const auto& a, const auto& b) { return a.size() > b.size(); });
  return loops;
}

// Scores the detection against the mesh's boundary loops of at least `min_loop` vertices: a
// loop is found by a hole (or by the border) when at least half of the loop's vertices have a
// detected point within 2 s; boundary precision = detected hole points within 2 s of a
// boundary vertex of the mesh.
void score_real_rims(const PointCloud& cloud, const HoleDetectionResult& res, float s,
                     std::size_t min_loop) {
  const auto loops = mesh_boundary_loops(cloud);
  std::vector<Vec3f> bverts;
  for (const auto& l : loops)
    for (Index i : l)
      bverts.push_back(cloud.positions[i]);
  if (bverts.empty()) return;
  const KdTree bt(bverts);
  auto covered = [&](const std::vector<Index>& det, const std::vector<Index>& loop) {
    if (det.empty()) return 0.0;
    std::vector<Vec3f> dp;
    for (Index i : det)
      dp.push_back(cloud.positions[i]);
    const KdTree dt(dp);
    std::size_t hit = 0;
    for (Index i : loop)
      if (std::sqrt(dt.nearest(cloud.positions[i]).sq_distance) <= 2 * s) ++hit;
    return double(hit) / double(loop.size());
  };
  std::size_t real = 0, by_hole = 0, by_border = 0, good = 0, total = 0;
  std::vector<Index> all_holes;
  for (const auto& h : res.holes) {
    all_holes.insert(all_holes.end(), h.boundary.begin(), h.boundary.end());
    for (Index i : h.boundary) {
      ++total;
      if (std::sqrt(bt.nearest(cloud.positions[i]).sq_distance) <= 2 * s) ++good;
    }
  }
  for (const auto& l : loops) {
    if (l.size() < min_loop) continue;
    ++real;
    const double ch = covered(all_holes, l), cb = covered(res.border, l);
    if (ch >= 0.5)
      ++by_hole;
    else if (cb >= 0.5)
      ++by_border;
    if (std::getenv("DETECT_VERBOSE")) {
      std::size_t flagged = 0;
      for (Index i : l)
        flagged += res.boundary_flags[i] ? 1 : 0;
      std::printf(
          "   mesh loop %zu vertices: covered by holes %.2f, by border %.2f, open-fan flagged "
          "%.2f\n",
          l.size(), ch, cb, double(flagged) / double(l.size()));
    }
  }
  std::printf(
      "   mesh boundary loops >= %zu vertices: %zu, found as holes %zu, as border %zu | hole "
      "boundary precision %.3f\n",
      min_loop, real, by_hole, by_border, total ? double(good) / double(total) : 0.0);
}

// Options from the environment (DETECT_FAN, DETECT_SHIFT, DETECT_PROBE, DETECT_CLEAR, DETECT_K,
// DETECT_CELL, DETECT_EMPTY, DETECT_COVER, DETECT_CURVES, DETECT_INWARD, DETECT_PAR, DETECT_SPUR,
// DETECT_CEMPTY, ...), for tuning without rebuilding.
DetectOptions options_from_env() {
  DetectOptions o;
  if (const char* v = std::getenv("DETECT_FAN")) o.fan_angle_deg = std::stof(v);
  if (const char* v = std::getenv("DETECT_SHIFT")) o.fan_centroid_shift = std::stof(v);
  if (const char* v = std::getenv("DETECT_PROBE")) o.fan_probe_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_CLEAR")) o.fan_probe_clearance = std::stof(v);
  if (const char* v = std::getenv("DETECT_NPROBE")) o.fan_narrow_probe_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_NCLEAR")) o.fan_narrow_probe_clearance = std::stof(v);
  if (const char* v = std::getenv("DETECT_NFACE")) o.fan_narrow_facing_deg = std::stof(v);
  if (const char* v = std::getenv("DETECT_CURVES")) o.rim_curve_holes = std::stoi(v) != 0;
  if (const char* v = std::getenv("DETECT_INWARD")) o.min_inward_fraction = std::stof(v);
  if (const char* v = std::getenv("DETECT_PAR")) o.min_rim_parallel = std::stof(v);
  if (const char* v = std::getenv("DETECT_SPUR")) o.curve_spur_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_CEMPTY")) o.min_curve_empty_ratio = std::stof(v);
  if (const char* v = std::getenv("DETECT_SADDLE")) o.min_saddle_cells = std::stof(v);
  if (const char* v = std::getenv("DETECT_K")) o.boundary_k = std::size_t(std::stoi(v));
  if (const char* v = std::getenv("DETECT_EMPTY")) o.min_empty_ratio = std::stof(v);
  if (const char* v = std::getenv("DETECT_CELL")) o.cell_factor = std::stof(v);
  if (const char* v = std::getenv("DETECT_COVER")) o.min_rim_coverage = std::stof(v);
  if (const char* v = std::getenv("DETECT_CCOVER")) o.min_curve_coverage = std::stof(v);
  if (const char* v = std::getenv("DETECT_LCOVER")) o.min_curve_loop_coverage = std::stof(v);
  if (const char* v = std::getenv("DETECT_LSTEP")) o.curve_loop_step = std::stof(v);
  if (const char* v = std::getenv("DETECT_NFRAC")) o.max_curve_narrow_fraction = std::stof(v);
  if (const char* v = std::getenv("DETECT_GROW")) o.hole_rim_grow_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_FAR")) o.connect_far_space = std::stoi(v) != 0;
  if (const char* v = std::getenv("DETECT_TWO")) o.require_two_sides = std::stoi(v) != 0;
  if (const char* v = std::getenv("DETECT_M26")) o.membrane_26_connected = std::stoi(v) != 0;
  if (const char* v = std::getenv("DETECT_WEDGE")) o.membrane_angle_deg = std::stof(v);
  if (const char* v = std::getenv("DETECT_OUTLIERS")) o.remove_outliers = std::stoi(v) != 0;
  if (const char* v = std::getenv("DETECT_ONR")) o.outlier_neighbor_ratio = std::stof(v);
  if (const char* v = std::getenv("DETECT_BAND")) o.max_band_cells = std::stoi(v);
  if (const char* v = std::getenv("DETECT_LINK")) o.curve_link_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_WIDE")) o.min_gap_spacings = std::stof(v);
  if (const char* v = std::getenv("DETECT_RATIO")) o.max_rim_spacing_ratio = std::stof(v);
  if (const char* v = std::getenv("DETECT_INTERIOR"))
    o.max_interior_samples = std::size_t(std::stoi(v));
  return o;
}

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void write_xyz_ply(const fs::path& path, const PointCloud& cloud) {
  std::ofstream out(path, std::ios::binary);
  out << "ply\nformat binary_little_endian 1.0\nelement vertex " << cloud.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
  for (const auto& p : cloud.positions)
    out.write(reinterpret_cast<const char*>(p.data()), 12);
}

}  // namespace

int main(int argc, char** argv) {
  fs::path data = SCANMEND_DEFAULT_DATA_DIR;
  fs::path dump;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--dump" && i + 1 < argc)
      dump = argv[++i];
    else if (a == "--only" && i + 1 < argc)
      only = argv[++i];
    else
      data = a;
  }
  Scores total[2];
  int cases[2] = {0, 0};
  for (const char* name : {"bunny_closed", "armadillo", "rocker_arm"}) {
    if (!only.empty() && only != name) continue;
    const PointCloud model = read_ply(data / (std::string(name) + ".ply")).cloud;
    const float s = mean_nn(model.positions);
    {
      double t = now();
      const auto res = detect_holes(model, options_from_env());
      t = now() - t;
      const auto ref = mesh_normals(model);
      PointCloud tmp = model;
      const KdTree tree(tmp.positions);
      const KnnGraph g = build_knn_graph(tree, 16);
      auto ne = estimate_normals(tmp, g);
      orient_normals_mst(tmp, g, ne.normals);
      std::printf(
          "%s complete: points %zu holes %zu border %zu false boundary points %.4f (%.2fs) cell "
          "%.5f s %.5f | orientation agreeing with mesh: labels %.4f (by labels %zu) mst %.4f\n",
          name, model.size(), res.holes.size(), res.border.size(),
          double(res.diagnostics.boundary_points) / double(model.size()), t, res.cell_size, s,
          agreement(res.oriented_normals, ref), res.diagnostics.oriented_by_labels,
          agreement(ne.normals, ref));
      for (const auto& h : res.holes)
        std::printf("   false hole r %.4f pts %zu conf %.2f saddle %.4f\n", h.radius,
                    h.boundary.size(), h.confidence, h.saddle_distance);
    }
    for (int trial = 0; trial < 3; ++trial)
      for (int noisy = 0; noisy < 2; ++noisy) {
        PointCloud cloud = model;
        cloud.triangles.clear();
        const auto truth = punch(cloud, 4, 1234u + std::uint32_t(trial) * 77u);
        if (noisy) add_noise(cloud, 0.3f * s, 99u + std::uint32_t(trial));
        double t = now();
        const auto res = detect_holes(cloud, options_from_env());
        t = now() - t;
        const Scores sc = score(cloud, truth, res, s);
        if (std::getenv("DETECT_VERBOSE"))
          for (const auto& th : truth)
            std::printf("   truth c (%.4f %.4f %.4f) r %.4f\n", th.center.x(), th.center.y(),
                        th.center.z(), th.radius);
        std::printf(
            "%s trial %d noise %.1fs: true %d detected %d matched %d | boundary prec %.3f rec "
            "%.3f | %.2fs\n",
            name, trial, noisy ? 0.3 : 0.0, sc.true_holes, sc.detected, sc.matched, sc.bprec,
            sc.brec, t);
        if (std::getenv("DETECT_VERBOSE"))
          std::printf(
              "   rejected: shallow %zu small %zu one-sided %zu coverage %zu empty %zu border "
              "%zu\n",
              res.diagnostics.rejected_membranes, res.diagnostics.rejected_small,
              res.diagnostics.rejected_one_sided, res.diagnostics.rejected_coverage,
              res.diagnostics.rejected_empty, res.diagnostics.border_membranes);
        for (const auto& h : res.holes) {
          float bd = 1e9f;
          for (const auto& tr : truth)
            bd = std::min(bd, (h.center - tr.center).norm() / tr.radius);
          std::printf("   hole r %.4f pts %zu conf %.2f closed %d off %.2f\n", h.radius,
                      h.boundary.size(), h.confidence, int(h.closed), bd);
        }
        Scores& tt = total[noisy];
        ++cases[noisy];
        tt.true_holes += sc.true_holes;
        tt.detected += sc.detected;
        tt.matched += sc.matched;
        tt.bprec += sc.bprec;
        tt.brec += sc.brec;
        if (!dump.empty()) {
          fs::create_directories(dump);
          const std::string stem =
              std::string(name) + "_t" + std::to_string(trial) + "_n" + std::to_string(noisy);
          write_xyz_ply(dump / (stem + ".ply"), cloud);
          std::ofstream gt(dump / (stem + ".truth"));
          gt << s << "\n";
          for (const auto& h : truth) {
            gt << h.center.x() << ' ' << h.center.y() << ' ' << h.center.z() << ' ' << h.radius
               << ' ' << h.removed.size();
            for (const auto& p : h.removed)
              gt << ' ' << p.x() << ' ' << p.y() << ' ' << p.z();
            gt << "\n";
          }
        }
      }
  }
  for (int noisy = 0; noisy < 2; ++noisy) {
    const Scores& tt = total[noisy];
    if (!tt.true_holes) continue;
    std::printf(
        "TOTAL noise %.1fs: recall %.3f precision %.3f boundary precision %.3f recall %.3f (mean "
        "over %d cases)\n",
        noisy ? 0.3 : 0.0, double(tt.matched) / tt.true_holes,
        tt.detected ? double(tt.matched) / tt.detected : 0.0, tt.bprec / cases[noisy],
        tt.brec / cases[noisy], cases[noisy]);
  }
  for (const char* name : {"bunny_scan", "room_fragment_rgb", "kinect_tabletop_rgb", "dragon"}) {
    if (!only.empty() && only != name) continue;
    const PointCloud cloud = read_ply(data / (std::string(name) + ".ply")).cloud;
    double t = now();
    const auto res = detect_holes(cloud, options_from_env());
    t = now() - t;
    const auto& d = res.diagnostics;
    std::printf(
        "%s: points %zu (outliers %zu) holes %zu border %zu | %.2fs (spacing %.2f boundary %.2f "
        "field %.2f flood "
        "%.2f holes %.2f) cells %zu blocks %zu/%zu maxima %zu passages %zu leaks %zu membranes "
        "%zu\n",
        name, cloud.size(), d.outliers, res.holes.size(), res.border.size(), t, d.seconds_spacing,
        d.seconds_boundary, d.seconds_field, d.seconds_flood, d.seconds_holes, d.stored_cells,
        d.stored_blocks, d.total_blocks, d.maxima, d.passages, d.leaks, d.membranes);
    std::printf(
        "   rejected: shallow %zu small %zu one-sided %zu coverage %zu empty %zu border %zu | "
        "holes from rim curves %zu\n",
        d.rejected_membranes, d.rejected_small, d.rejected_one_sided, d.rejected_coverage,
        d.rejected_empty, d.border_membranes, d.curve_holes);
    if (!cloud.triangles.empty()) score_real_rims(cloud, res, res.mean_nn, 10);
    for (const auto& h : res.holes)
      std::printf("   hole %d centre (%.4f %.4f %.4f) r %.4f pts %zu conf %.2f closed %d\n", h.id,
                  h.center.x(), h.center.y(), h.center.z(), h.radius, h.boundary.size(),
                  h.confidence, int(h.closed));
  }
  return 0;
}
