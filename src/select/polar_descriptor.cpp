#include "scanmend/select/polar_descriptor.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Cholesky>

#include "scanmend/core/error.h"

namespace scanmend {

PolarDescriptor compute_polar_descriptor(std::span<const Vec3f> positions,
                                         std::span<const float> k1, std::span<const float> k2,
                                         std::span<const Vec3f> colors,
                                         std::span<const Index> indices, const LocalFrame& frame,
                                         const PolarDescriptorOptions& options) {
  SCANMEND_CHECK(options.rings > 0 && options.sectors > 0 && options.sectors % 24 == 0,
                 "polar descriptor needs rings > 0 and sectors a multiple of 24");
  SCANMEND_CHECK(options.inner_radius >= 0 && options.outer_radius > options.inner_radius,
                 "polar descriptor radii must satisfy 0 <= inner < outer");
  PolarDescriptor d;
  d.rings = options.rings, d.sectors = options.sectors;
  d.inner_radius = options.inner_radius, d.outer_radius = options.outer_radius;
  const std::size_t cells = std::size_t(d.rings) * d.sectors;
  std::vector<double> acc(cells * kPolarChannels, 0.0), wacc(cells, 0.0);
  const double ring_width = (d.outer_radius - d.inner_radius) / d.rings;
  const double sector_width = 2 * std::numbers::pi / d.sectors;
  float ch[kPolarChannels];
  for (Index i : indices) {
    const Vec3f l = frame.to_local(positions[i]);
    const double rho = std::hypot(double(l.x()), double(l.y()));
    if (rho < d.inner_radius || rho > d.outer_radius) continue;
    double phi = std::atan2(double(l.y()), double(l.x()));
    if (phi < 0) phi += 2 * std::numbers::pi;
    // Cell centres sit at ring + 0.5, sector + 0.5.
    const double a = (rho - d.inner_radius) / ring_width - 0.5;
    const double b = phi / sector_width - 0.5;
    const int a0 = int(std::floor(a)), b0 = int(std::floor(b));
    const double fa = a - a0, fb = b - b0;
    ch[kHeight] = l.z();
    ch[kK1] = k1.empty() ? 0.f : k1[i];
    ch[kK2] = k2.empty() ? 0.f : k2[i];
    for (int c = 0; c < 3; ++c)
      ch[kRed + c] = colors.empty() ? 0.f : colors[i][c];
    ch[kX] = l.x(), ch[kY] = l.y();
    for (int da = 0; da < 2; ++da) {
      const int ring = a0 + da;
      if (ring < 0 || ring >= d.rings) continue;  // beyond the outer centres: one ring only
      const double wa = da ? fa : 1 - fa;
      for (int db = 0; db < 2; ++db) {
        const int sector = ((b0 + db) % d.sectors + d.sectors) % d.sectors;
        const double wgt = wa * (db ? fb : 1 - fb);
        const std::size_t cell = std::size_t(ring) * d.sectors + sector;
        wacc[cell] += wgt;
        for (int c = 0; c < kPolarChannels; ++c)
          acc[cell * kPolarChannels + c] += wgt * ch[c];
      }
    }
  }
  d.values.assign(cells * kPolarChannels, 0.f);
  d.weight.assign(cells, 0.f);
  for (std::size_t cell = 0; cell < cells; ++cell) {
    d.weight[cell] = float(wacc[cell]);
    if (wacc[cell] > 0)
      for (int c = 0; c < kPolarChannels; ++c)
        d.values[cell * kPolarChannels + c] = float(acc[cell * kPolarChannels + c] / wacc[cell]);
  }
  return d;
}

PolarReference prepare_polar_reference(const PolarDescriptor& reference,
                                       const PolarCompareOptions& options) {
  PolarReference out;
  out.descriptor = &reference;
  out.options = options;
  const int ns = reference.sectors, nr = reference.rings;
  // The reference's own spread sets the scales (a flat grey rim must not make every tiny
  // difference huge, hence the floors).
  int ref_valid = 0;
  double hs = 0, hs2 = 0, ks = 0, ks2 = 0, cs[3] = {0, 0, 0}, cs2[3] = {0, 0, 0};
  for (int r = 0; r < nr; ++r)
    for (int s = 0; s < ns; ++s) {
      if (!reference.valid(r, s, options.min_weight)) continue;
      ++ref_valid;
      const double h = reference.at(r, s, kHeight);
      hs += h, hs2 += h * h;
      for (int c = kK1; c <= kK2; ++c) {
        const double k = reference.at(r, s, c);
        ks += k, ks2 += k * k;
      }
      for (int c = 0; c < 3; ++c) {
        const double x = reference.at(r, s, kRed + c);
        cs[c] += x, cs2[c] += x * x;
      }
    }
  out.valid_cells = ref_valid;
  if (ref_valid == 0) return out;
  auto stdev = [](double s, double s2, double n) {
    return std::sqrt(std::max(0.0, s2 / n - (s / n) * (s / n)));
  };
  out.height_scale = std::max<double>(options.height_floor, stdev(hs, hs2, ref_valid));
  out.curvature_scale = std::max<double>(options.curvature_floor, stdev(ks, ks2, 2.0 * ref_valid));
  double c_var = 0;
  for (int c = 0; c < 3; ++c)
    c_var += std::pow(stdev(cs[c], cs2[c], ref_valid), 2);
  out.color_scale = std::max<double>(options.color_floor, std::sqrt(c_var / 3));
  return out;
}

PolarDistance compare_polar(const PolarReference& ref, const PolarDescriptor& other, int rotation,
                            bool mirrored) {
  SCANMEND_CHECK(ref.descriptor, "compare_polar: the reference is not prepared");
  const PolarDescriptor& reference = *ref.descriptor;
  const PolarCompareOptions& options = ref.options;
  SCANMEND_CHECK(reference.rings == other.rings && reference.sectors == other.sectors,
                 "polar descriptors of different shapes");
  const int ns = reference.sectors, nr = reference.rings;
  const int shift = ((rotation % 24 + 24) % 24) * (ns / 24);
  PolarDistance out;
  if (ref.valid_cells == 0) return out;
  // Residuals on the common cells. Height: the difference minus its best plane a + b x + c y
  // (cell-centre coordinates), solved by 3 × 3 normal equations.
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  double dh2 = 0, dk2 = 0, dc2 = 0;
  int overlap = 0;
  for (int r = 0; r < nr; ++r) {
    for (int s = 0; s < ns; ++s) {
      const int so = mirrored ? ns - 1 - s : s;
      const int t = (so + shift) % ns;
      if (!reference.valid(r, t, options.min_weight) || !other.valid(r, s, options.min_weight))
        continue;
      ++overlap;
      const double dh = reference.at(r, t, kHeight) - other.at(r, s, kHeight);
      const Eigen::Vector3d row(1.0, reference.at(r, t, kX), reference.at(r, t, kY));
      ata += row * row.transpose();
      atb += row * dh;
      dh2 += dh * dh;
      for (int c = kK1; c <= kK2; ++c) {
        const double dk = reference.at(r, t, c) - other.at(r, s, c);
        dk2 += dk * dk;
      }
      for (int c = kRed; c <= kBlue; ++c) {
        const double dc = reference.at(r, t, c) - other.at(r, s, c);
        dc2 += dc * dc;
      }
    }
  }
  out.overlap = overlap;
  out.comparable = overlap > 0 && overlap >= options.min_overlap * ref.valid_cells;
  if (!out.comparable) {
    out.geometry = out.color = std::numeric_limits<float>::infinity();
    return out;
  }
  double residual2 = std::max(0.0, dh2 - atb[0] * atb[0] / overlap);  // offset removed
  if (options.remove_tilt && overlap >= 6) {
    // Σ (dh − row·x)² = Σ dh² − atbᵀ x at the least-squares optimum.
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive()) {
      const Eigen::Vector3d x = ldlt.solve(atb);
      residual2 = std::max(0.0, dh2 - atb.dot(x));
    }
  }
  const double rms_h = std::sqrt(residual2 / overlap);
  const double rms_k = std::sqrt(dk2 / (2.0 * overlap));
  const double rms_c = std::sqrt(dc2 / (3.0 * overlap));
  out.geometry =
      float(rms_h / ref.height_scale + options.curvature_weight * rms_k / ref.curvature_scale);
  out.color = float(rms_c / ref.color_scale);
  return out;
}

PolarDistance compare_polar(const PolarDescriptor& reference, const PolarDescriptor& other,
                            int rotation, bool mirrored, const PolarCompareOptions& options) {
  SCANMEND_CHECK(reference.rings == other.rings && reference.sectors == other.sectors,
                 "polar descriptors of different shapes");
  return compare_polar(prepare_polar_reference(reference, options), other, rotation, mirrored);
}

}  // namespace scanmend
