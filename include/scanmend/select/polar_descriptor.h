#pragma once
// A dense polar descriptor of the annulus around a hole or a candidate centre (beyond the paper:
// its §5.2.2 signatures are whole-patch statistics, blind to where things are). The annulus is
// resampled on n_r rings × n_s sectors of its reference frame; each cell holds height above the
// plane, κ1, κ2 and RGB. Rotating a patch by i × 15° is then a cyclic shift of the sectors and
// mirroring it reverses them, so all 48 alignments are shifts of one small array.

#include <span>
#include <vector>

#include "scanmend/core/types.h"
#include "scanmend/select/local_frame.h"

namespace scanmend {

struct PolarDescriptorOptions {
  int rings = 4;           ///< n_r
  int sectors = 24;        ///< n_s, a multiple of 24 (one rotation step = n_s / 24 sectors)
  float inner_radius = 0;  ///< annulus radii in model units, 0 ≤ inner < outer
  float outer_radius = 1;
  /// A cell is valid when the bilinear splat weight it received is at least this.
  float min_weight = 0.5f;
};

/// Channels of a cell, in this order.
/// kX, kY: the splat-weighted mean position of the cell's points in the plane (the tilt fit
/// uses it instead of the cell centre, which the points need not average to).
enum PolarChannel : int { kHeight = 0, kK1, kK2, kRed, kGreen, kBlue, kX, kY, kPolarChannels };

struct PolarDescriptor {
  int rings = 0, sectors = 0;
  float inner_radius = 0, outer_radius = 0;
  /// rings × sectors × kPolarChannels weighted means, cell (r, s) at (r · sectors + s).
  std::vector<float> values;
  std::vector<float> weight;  ///< rings × sectors splat weights

  bool valid(int ring, int sector, float min_weight) const {
    return weight[std::size_t(ring) * sectors + sector] >= min_weight;
  }
  float at(int ring, int sector, int channel) const {
    return values[(std::size_t(ring) * sectors + sector) * kPolarChannels + channel];
  }
};

/// Resamples the points `indices` into the polar grid of `frame` (angle measured from u toward
/// v). Each point is splatted bilinearly in (radius, angle) onto its 4 nearest cell centres, the
/// angle wrapping around. Missing inputs (empty k1/k2 or colors) leave those channels at 0.
/// @param[in] positions  #P locations; k1, k2: #P curvatures or empty; colors: #P RGB or empty
PolarDescriptor compute_polar_descriptor(std::span<const Vec3f> positions,
                                         std::span<const float> k1, std::span<const float> k2,
                                         std::span<const Vec3f> colors,
                                         std::span<const Index> indices, const LocalFrame& frame,
                                         const PolarDescriptorOptions& options);

struct PolarCompareOptions {
  float min_weight = 0.5f;
  /// Fraction of the reference's valid cells that must also be valid in the other descriptor.
  float min_overlap = 0.6f;
  /// Scales that make the channels comparable: height residuals are divided by
  /// max(height_floor, std of the reference heights), curvature and colour likewise.
  float height_floor = 1e-3f, curvature_floor = 1e-2f, color_floor = 0.02f;
  float curvature_weight = 0.5f;  ///< weight of the curvature term against height
  /// Remove the best plane a + b x + c y from the height difference (the two reference planes
  /// were fitted to different points; ICP aligns them later).
  bool remove_tilt = true;
};

/// Distances of `other` to `reference` when `other` is rotated by rotation × 15° after an
/// optional mirror (v → −v): other's sector s lands on reference sector
/// (mirrored ? n_s − 1 − s : s) + rotation · n_s / 24 (mod n_s).
struct PolarDistance {
  float geometry = 0;  ///< rms height residual / scale + curvature_weight · rms κ diff / scale
  float color = 0;     ///< rms RGB difference / scale
  int overlap = 0;     ///< cells valid in both
  bool comparable = false;  ///< overlap reached min_overlap
};

PolarDistance compare_polar(const PolarDescriptor& reference, const PolarDescriptor& other,
                            int rotation, bool mirrored, const PolarCompareOptions& options = {});

/// A reference descriptor with what compare_polar derives from it alone (its valid cells and
/// channel scales), computed once: the selector compares one hole against thousands of
/// alignments of hundreds of candidates.
struct PolarReference {
  const PolarDescriptor* descriptor = nullptr;  ///< must outlive this
  PolarCompareOptions options;
  int valid_cells = 0;
  double height_scale = 1, curvature_scale = 1, color_scale = 1;
};

/// Prepares `reference` (kept by pointer) for repeated comparisons under `options`.
PolarReference prepare_polar_reference(const PolarDescriptor& reference,
                                       const PolarCompareOptions& options = {});

/// compare_polar(*reference.descriptor, other, rotation, mirrored, reference.options), with the
/// same arithmetic: equal results bit for bit.
PolarDistance compare_polar(const PolarReference& reference, const PolarDescriptor& other,
                            int rotation, bool mirrored);

}  // namespace scanmend
