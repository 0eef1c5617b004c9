// The scan's noise continued into a hole's new points (docs/fill.md, "Session 9: the scan's
// noise"). The fill's surfaces (thin-plate splines, copies read through an inverse-distance
// average) are smooth; in a noisy scan a smooth patch is what tells the repair from its
// surroundings.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Cholesky>

#include "fill_internal.h"
#include "scanmend/core/hash_random.h"
#include "scanmend/select/local_frame.h"

namespace scanmend::fill_detail {
namespace {

constexpr int kRoughnessNeighbors = 16;
// The band: input points within this many spacings of the hole's rim.
constexpr float kBandSpacings = 3.0f;

// A standard normal draw (Box–Muller) for point `i` of hole `hole`: it depends on them only,
// whatever the thread count.
float gaussian(int hole, std::size_t i) {
  const std::uint64_t a = splitmix64((std::uint64_t(std::uint32_t(hole)) << 32) ^ std::uint64_t(i));
  const std::uint64_t b = splitmix64(a);
  const double u1 = (double(a >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = double(b >> 11) * 0x1.0p-53;
  return float(std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2));
}

}  // namespace

double quadric_roughness(std::span<const Vec3f> points, const KdTree& tree,
                         std::span<const Vec3f> queries) {
  double sum = 0;
  std::size_t count = 0;
  std::vector<Neighbor> nb;
  std::vector<Index> idx;
  for (const Vec3f& q : queries) {
    tree.knn(q, kRoughnessNeighbors, nb);
    if (nb.size() < 10) continue;
    idx.clear();
    for (const Neighbor& m : nb)
      idx.push_back(m.index);
    // Height over the neighbourhood's plane (origin under the query) as a quadric of the
    // in-plane coordinates; the residual at the query, whose own height enters the fit.
    const LocalFrame f = recenter_frame(fit_local_frame(points, idx), q);
    Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (const Index i : idx) {
      const Vec3f l = f.to_local(points[i]);
      const double x = l.x(), y = l.y();
      Eigen::Matrix<double, 6, 1> row;
      row << 1, x, y, x * x, x * y, y * y;
      ata += row * row.transpose();
      atb += row * double(l.z());
    }
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(ata);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::Matrix<double, 6, 1> c = ldlt.solve(atb);
    if (!c.allFinite()) continue;
    const double residual = double(f.to_local(q).z()) - c[0];
    sum += residual * residual;
    ++count;
  }
  return count > 0 ? std::sqrt(sum / double(count)) : 0.0;
}

void match_scan_noise(const FillPreparation::Impl& s, const Hole& hole, const FillOptions& options,
                      HoleOutput& out) {
  out.report.rim_roughness = out.report.noise_sigma = 0;
  const std::size_t n = out.positions.size();
  if (!options.match_noise || n == 0 || hole.boundary.empty()) return;
  const float unit = out.report.sample_spacing > 0 ? out.report.sample_spacing : s.spacing;
  // The band: the input points near the rim, whose roughness is the scan's here.
  std::vector<Index> band;
  std::vector<Neighbor> nb;
  for (const Index i : hole.boundary) {
    s.tree->radius(s.cloud.positions[i], kBandSpacings * unit, nb);
    for (const Neighbor& m : nb)
      band.push_back(m.index);
  }
  std::sort(band.begin(), band.end());
  band.erase(std::unique(band.begin(), band.end()), band.end());
  std::vector<Vec3f> band_pos;
  band_pos.reserve(band.size());
  for (const Index i : band)
    band_pos.push_back(s.cloud.positions[i]);
  const double band_sigma = quadric_roughness(s.cloud.positions, *s.tree, band_pos);
  out.report.rim_roughness = band_sigma;
  if (!(band_sigma >= options.min_noise_spacings * unit)) return;
  // The new points' own roughness, among the band and themselves; only what is missing is added.
  std::vector<Vec3f> local = band_pos;
  local.insert(local.end(), out.positions.begin(), out.positions.end());
  const KdTree local_tree(local);
  const double own = quadric_roughness(local, local_tree, out.positions);
  const double sigma = std::sqrt(std::max(0.0, band_sigma * band_sigma - own * own));
  if (!(sigma > 0)) return;
  // Along the normal; on a depth frame's lattice along the pixel's ray, the camera's own axis of
  // error, so that the points stay on their pixels.
  for (std::size_t i = 0; i < n; ++i) {
    Vec3f& p = out.positions[i];
    const Vec3f dir =
        out.report.on_lattice && p.norm() > 0 ? Vec3f(p.normalized()) : out.normals[i];
    p += float(sigma) * gaussian(hole.id, i) * dir;
  }
  out.report.noise_sigma = sigma;
}

}  // namespace scanmend::fill_detail
