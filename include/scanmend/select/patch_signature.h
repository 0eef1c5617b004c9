#pragma once
// Digital signatures of a patch and their similarity (paper §5.2.2, Eqs. 7–9).

#include <array>
#include <span>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

/// f1..f6 = mean, max, min of κ1 then of κ2 (Eq. 7); g1..g9 = mean, max, min of R, then G, then B.
struct PatchSignature {
  std::array<float, 6> geometry{};
  std::array<float, 9> color{};
  std::size_t count = 0;  ///< points the statistics were taken over (0: all zeros)
};

/// Signatures of the points `indices`.
/// @param[in] k1, k2  #P principal curvatures (κ1 ≥ κ2), or both empty (geometry stays zero)
/// @param[in] colors  #P RGB colours, or empty (colour stays zero)
PatchSignature compute_patch_signature(std::span<const float> k1, std::span<const float> k2,
                                       std::span<const Vec3f> colors,
                                       std::span<const Index> indices);

/// Similarity of Eqs. 8–9 between one reference signature and n others.
/// S_j = (1 − d_j / d_max,j)^r with d_j = |f_j^ref − f_j^other| and d_max,j the largest d_j over
/// the n others (S_j = 1 when every other agrees on signature j); similarity = Σ w_j S_j / Σ w_j.
/// @param[in] reference  m signature values of the hole patch
/// @param[in] others     n × m values, row-major
/// @param[in] weights    m weights w_j ≥ 0, not all zero
/// @param[in] r          the sensitivity exponent (the paper sets r = 2)
/// @return n similarities in [0, 1]
std::vector<float> signature_similarity(std::span<const float> reference,
                                        std::span<const float> others,
                                        std::span<const float> weights, float r = 2.0f);

}  // namespace scanmend
