#include "surface_sample.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <random>
#include <vector>

#include "scanmend/io/ply.h"

namespace scanmend::bench {
namespace {

// Uniform double in [0, 1) from the generator's bits, the same on every standard library
// (std::uniform_real_distribution is not specified bit for bit).
double unit(std::mt19937_64& rng) {
  return double(rng() >> 11) * 0x1.0p-53;
}

std::filesystem::path data_dir() {
  if (const char* env = std::getenv("SCANMEND_DATA")) return env;
  return SCANMEND_DEFAULT_DATA_DIR;
}

PointCloud sample_triangles(const PointCloud& mesh, std::size_t count, std::uint64_t seed) {
  std::vector<double> cumulative(mesh.triangles.size());
  double total = 0;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Vec3d a = mesh.positions[tri[0]].cast<double>(),
                b = mesh.positions[tri[1]].cast<double>(),
                c = mesh.positions[tri[2]].cast<double>();
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative[t] = total;
  }
  std::mt19937_64 rng(seed);
  // Triangle of each sample first, then sorted: the points come out in the mesh's face order,
  // as coherent as a scanner's or a mesh exporter's vertex order (a random order would make
  // every stage pay cache misses that real files do not cause; shuffle_points measures that).
  std::vector<std::size_t> tri_of(count);
  for (auto& t : tri_of)
    t = std::min<std::size_t>(
        std::size_t(std::upper_bound(cumulative.begin(), cumulative.end(), unit(rng) * total) -
                    cumulative.begin()),
        cumulative.size() - 1);
  std::sort(tri_of.begin(), tri_of.end());
  PointCloud out;
  out.positions.reserve(count);
  for (const std::size_t t : tri_of) {
    const auto& tri = mesh.triangles[t];
    // Uniform in the triangle: the square-root warp of two uniforms (Osada et al. 2002).
    const double s = std::sqrt(unit(rng)), v = unit(rng);
    const Vec3d p = (1 - s) * mesh.positions[tri[0]].cast<double>() +
                    s * (1 - v) * mesh.positions[tri[1]].cast<double>() +
                    s * v * mesh.positions[tri[2]].cast<double>();
    out.positions.push_back(p.cast<float>());
  }
  return out;
}

// A closed, curved, non-convex fallback: r(θ, φ) = 1 + 0.2 sin 5θ cos 4φ, sampled at uniform
// sphere directions (not uniform by area, which the benchmark does not need).
PointCloud bumpy_sphere(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  PointCloud out;
  out.positions.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 2 * unit(rng) - 1, phi = 2 * std::numbers::pi * unit(rng);
    const double theta = std::acos(z), s = std::sqrt(1 - z * z);
    const double r = 1 + 0.2 * std::sin(5 * theta) * std::cos(4 * phi);
    out.positions.push_back(
        Vec3d(r * s * std::cos(phi), r * s * std::sin(phi), r * z).cast<float>());
  }
  return out;
}

}  // namespace

void shuffle_points(PointCloud& cloud, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto& p = cloud.positions;
  for (std::size_t i = p.size(); i > 1; --i)  // Fisher–Yates with our own uniform draw
    std::swap(p[i - 1], p[std::size_t(unit(rng) * double(i))]);
}

SurfaceSample sample_benchmark_surface(std::size_t count, std::uint64_t seed) {
  const std::filesystem::path dragon = data_dir() / "dragon.ply";
  if (std::filesystem::exists(dragon)) {
    const ReadResult mesh = read_ply(dragon);
    if (!mesh.cloud.triangles.empty())
      return {sample_triangles(mesh.cloud, count, seed),
              "dragon.ply, " + std::to_string(count) + " area-uniform samples"};
  }
  return {bumpy_sphere(count, seed), "dragon.ply not found (" + dragon.string() +
                                         "); synthetic bumpy sphere, " + std::to_string(count) +
                                         " points"};
}

}  // namespace scanmend::bench
