#include "scanmend/select/patch_signature.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

// mean, max, min of values[i] for i in indices, written to out[0..2].
template <class Get>
void stats(std::span<const Index> indices, Get get, float* out) {
  double sum = 0;
  float mx = -std::numeric_limits<float>::max(), mn = std::numeric_limits<float>::max();
  for (Index i : indices) {
    const float x = get(i);
    sum += x;
    mx = std::max(mx, x), mn = std::min(mn, x);
  }
  out[0] = float(sum / double(indices.size()));
  out[1] = mx, out[2] = mn;
}

}  // namespace

PatchSignature compute_patch_signature(std::span<const float> k1, std::span<const float> k2,
                                       std::span<const Vec3f> colors,
                                       std::span<const Index> indices) {
  SCANMEND_CHECK(k1.size() == k2.size(), "k1 and k2 must have the same size");
  PatchSignature s;
  s.count = indices.size();
  if (indices.empty()) return s;
  if (!k1.empty()) {
    stats(
        indices, [&](Index i) { return k1[i]; }, s.geometry.data());
    stats(
        indices, [&](Index i) { return k2[i]; }, s.geometry.data() + 3);
  }
  if (!colors.empty())
    for (int c = 0; c < 3; ++c)
      stats(
          indices, [&](Index i) { return colors[i][c]; }, s.color.data() + 3 * c);
  return s;
}

std::vector<float> signature_similarity(std::span<const float> reference,
                                        std::span<const float> others,
                                        std::span<const float> weights, float r) {
  const std::size_t m = reference.size();
  SCANMEND_CHECK(m > 0 && weights.size() == m && others.size() % m == 0,
                 "signature sizes disagree");
  const std::size_t n = others.size() / m;
  double wsum = 0;
  for (float w : weights)
    wsum += w;
  SCANMEND_CHECK(wsum > 0, "signature weights must not all be zero");
  std::vector<float> dmax(m, 0.f);
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t j = 0; j < m; ++j)
      dmax[j] = std::max(dmax[j], std::abs(reference[j] - others[a * m + j]));
  std::vector<float> sim(n);
  for (std::size_t a = 0; a < n; ++a) {
    double s = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const double d = std::abs(reference[j] - others[a * m + j]);
      const double x = dmax[j] > 0 ? 1.0 - d / dmax[j] : 1.0;
      const double sj = r == 2.0f ? x * x : std::pow(x, double(r));
      s += weights[j] * sj;
    }
    sim[a] = float(s / wsum);
  }
  return sim;
}

}  // namespace scanmend
