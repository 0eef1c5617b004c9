#pragma once
// JSON for the fill report (`scanmend fill --report`) and for candidate rankings
// (`scanmend candidates`). Candidate centres are written with the file index of their centre
// point (PointCloud::source_index_of).

#include <string>

#include <nlohmann/json.hpp>

#include "scanmend/core/point_cloud.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/select/rank_candidates.h"

namespace scanmend {

/// {"center": [..], "center_index": i, "rotation_deg": r, "mirrored": b, "score": s,
///  "signature_similarity": s, "dense_distance": d, "patch_points": n}
nlohmann::json candidate_to_json(const Candidate& candidate, const PointCloud& cloud);

/// {"hole": id, "context_radius": R, "spacing": s, "geometry": [...], "color": [...], ...}
nlohmann::json ranking_to_json(const CandidateRanking& ranking, int hole_id,
                               const PointCloud& cloud);

/// {"points_added": n, "seconds": t, "holes": [{per-hole report}]}
nlohmann::json fill_report_to_json(const FillResult& result, const PointCloud& cloud);

}  // namespace scanmend
