#pragma once
// Filling from other scans (paper §1: patches come from "the context of the model itself, or
// other models' geometric and texture information"; issue 6). Candidate patches are drawn from
// the input and from every donor cloud and ranked together by the same similarity (signatures,
// then the dense re-ranking), for geometry and colour separately.
//
// How: the donors join the input in one merged cloud, each moved far from the input and from
// each other so that no neighbourhood (kNN graph, normals, curvatures) mixes two scans. The
// hole's context, its rim band and its new points only ever meet input points; every candidate
// is compared in its own local frame (§5.1), so a donor's pose does not matter; the chosen copy
// is aligned by ICP / coloured ICP, warped, and resampled at the hole's rim density as usual.
// The shared preparation (normals, curvatures, the candidates' signatures) is computed once per
// run on the merged cloud and serves every hole. See docs/fill.md, "Donors".

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "scanmend/core/point_cloud.h"
#include "scanmend/detect/detect_holes.h"
#include "scanmend/fill/fill_holes.h"

namespace scanmend {

/// A cloud candidate patches may also come from.
struct Donor {
  std::string name;                   ///< shown in reports (e.g. the file name)
  const PointCloud* cloud = nullptr;  ///< positions; normals and colours optional
};

struct DonorOptions {
  /// Use no patch of the input itself (`--donor-only`): every input point is excluded from
  /// candidate patches, so only donors provide them.
  bool donor_only = false;
  /// Donor coordinates are scaled by this about each donor's centroid before use, for a donor
  /// scanned in other units (the density needs no scaling: new points are resampled at the
  /// hole's rim spacing whatever the source's density).
  float scale = 1.0f;
};

/// The input and its donors as one cloud.
struct DonorSources {
  struct Range {
    std::string name;  ///< "input" for the input, else Donor::name
    Index begin = 0, end = 0;
    /// merged = scale · (own − pivot) + pivot + offset (scale 1 and offset 0 for the input)
    Vec3f offset = Vec3f::Zero(), pivot = Vec3f::Zero();
    float scale = 1.0f;
  };
  PointCloud cloud;  ///< input points first with their indices unchanged, then each donor's
  /// The input's holes and border; oriented normals for every merged point; with donor_only
  /// every input point is also listed in `border`, which is what excludes a point from candidate
  /// patches (fill_preparation.cpp).
  HoleDetectionResult holes;
  std::vector<Range> ranges;  ///< [0] is the input, then the donors in order

  /// The range holding merged point i.
  const Range& source_of(Index i) const;
  /// A merged position back in the coordinates of the cloud it came from.
  Vec3f own_position(Index i, const Vec3f& merged) const;
};

/// Builds the merged cloud. Throws InputError when a donor is empty, and PreconditionError on a
/// null donor cloud or a scale ≤ 0. Donor normals are used when present, otherwise estimated
/// (PCA, 16 neighbours) and oriented (MST) on the donor alone. A donor without colours, when the
/// input has colours, is coloured mid-grey (its colour candidates then only match grey holes).
DonorSources merge_donors(const PointCloud& input, const HoleDetectionResult& holes,
                          std::span<const Donor> donors, const DonorOptions& options = {});

/// fill_holes over the input and its donors: the new points of the input's holes, as
/// fill_holes(input, holes, options) returns them (filled_cloud(input, result) gives the repaired
/// input). `sources`, when given, receives the merged cloud for donor_report_to_json.
FillResult fill_holes_with_donors(const PointCloud& input, const HoleDetectionResult& holes,
                                  std::span<const Donor> donors, const FillOptions& options = {},
                                  const DonorOptions& donor_options = {},
                                  DonorSources* sources = nullptr);

/// fill_report_to_json, with each candidate and chosen patch also naming its `"source"` and its
/// centre given in that source's own coordinates (and `center_index` in that file's order).
nlohmann::json donor_fill_report_to_json(const FillResult& result, const DonorSources& sources);

}  // namespace scanmend
