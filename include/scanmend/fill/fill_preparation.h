#pragma once
// What every hole of one cloud shares, computed once (paper §5.2.1 and §5.2): the kd-tree, the
// 16-NN graph, oriented normals, principal curvatures and the selector's exclusion mask. An
// interactive front end (`scanmend serve`) prepares once and then ranks, previews and fills one
// hole at a time without recomputing them.

#include <memory>

#include "scanmend/core/point_cloud.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/fill_options.h"
#include "scanmend/select/rank_candidates.h"

namespace scanmend {

/// The shared preparation of one cloud and its holes.
///
/// It keeps references to the cloud and the detection result passed to prepare_fill: the caller
/// keeps both alive and unchanged while the preparation is used. All const member functions, and
/// the free functions taking a `const FillPreparation&`, may be called concurrently.
///
/// Candidate rankings are cached per hole id: rank_hole_candidates (and fill_holes, and
/// preview_patch) reuse a hole's ranking when it was computed with CandidateOptions equal to the
/// requested ones in every field except `progress` (compared field by field); otherwise the
/// ranking is recomputed and replaces the cached one. A ranking is deterministic, so a cached and
/// a recomputed ranking are identical.
class FillPreparation {
 public:
  struct Impl;
  explicit FillPreparation(std::unique_ptr<Impl> impl);
  ~FillPreparation();
  FillPreparation(const FillPreparation&) = delete;
  FillPreparation& operator=(const FillPreparation&) = delete;

  const PointCloud& input() const;           ///< the cloud given to prepare_fill
  const HoleDetectionResult& holes() const;  ///< the holes given to prepare_fill
  /// The cloud as the pipeline reads it: input positions and colours, oriented unit normals.
  const PointCloud& oriented() const;
  float spacing() const;  ///< the sampling spacing used (the detector's, else estimated)
  /// The hole with this id; PreconditionError when there is none.
  const Hole& hole(int hole_id) const;

  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

/// Prepares `cloud` (#P points, normals and colours optional) and `holes` (its detection result;
/// holes_from_json results work too: missing oriented normals are estimated) for filling.
/// `options` is read for its progress callback only (stage "fill prepare").
std::shared_ptr<const FillPreparation> prepare_fill(const PointCloud& cloud,
                                                    const HoleDetectionResult& holes,
                                                    const FillOptions& options = {});

/// The candidate ranking of one hole, as fill_holes sees it (cached, see FillPreparation).
/// Throws PreconditionError when no hole has id `hole_id`.
CandidateRanking rank_hole_candidates(const FillPreparation& prep, int hole_id,
                                      const CandidateOptions& options = {});

/// True when `a` and `b` give the same ranking: every field equal except `progress`.
bool same_candidate_options(const CandidateOptions& a, const CandidateOptions& b);

}  // namespace scanmend
