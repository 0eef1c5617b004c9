#pragma once
// The repeated relief of the select and fill tests: an asymmetric motif on a 20 × 20 lattice —
// an elongated bump at 30° and a round one off its axis — so that only a translation by the
// lattice (no rotation, no mirror) maps it onto itself. Features are a few spacings wide, like
// the test holes (radius 5).

#include <cmath>

namespace scanmend::test {

constexpr float kPeriod = 20.f;

inline float relief(float x, float y) {
  const float ax = std::remainder(x - 6.f, kPeriod), ay = std::remainder(y - 7.f, kPeriod);
  const float c = std::cos(0.5236f), s = std::sin(0.5236f);
  const float a = c * ax + s * ay, b = -s * ax + c * ay;
  const float bx = std::remainder(x - 6.f, kPeriod), by = std::remainder(y - 14.f, kPeriod);
  return 1.5f * std::exp(-(a * a / (2 * 3.5f * 3.5f) + b * b / (2 * 1.8f * 1.8f))) +
         1.0f * std::exp(-(bx * bx + by * by) / (2 * 2.0f * 2.0f));
}

}  // namespace scanmend::test
