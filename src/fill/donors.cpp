#include "scanmend/fill/donors.h"

#include <algorithm>

#include "scanmend/core/error.h"
#include "scanmend/fill/fill_report_json.h"
#include "scanmend/geometry/estimate_normals.h"
#include "scanmend/geometry/orient_normals.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {
namespace {

// A donor's own oriented unit normals: its file's, else PCA + MST on the donor alone (never on
// the merged cloud, whose graph must not be asked to orient two scans at once).
std::vector<Vec3f> donor_normals(const PointCloud& donor) {
  std::vector<Vec3f> n;
  if (donor.has_normals()) {
    n = donor.normals;
  } else {
    const KdTree tree(donor.positions);
    const KnnGraph graph = build_knn_graph(tree, std::min<std::size_t>(16, donor.size() - 1));
    n = estimate_normals(donor, graph).normals;
    orient_normals_mst(donor, graph, n);
  }
  for (Vec3f& v : n) {
    const float l = v.norm();
    v = l > 0 ? Vec3f(v / l) : Vec3f(Vec3f::UnitZ());
  }
  return n;
}

}  // namespace

const DonorSources::Range& DonorSources::source_of(Index i) const {
  for (const Range& r : ranges)
    if (i >= r.begin && i < r.end) return r;
  SCANMEND_CHECK(false, "donors: point index out of range");
  return ranges.front();
}

Vec3f DonorSources::own_position(Index i, const Vec3f& merged) const {
  const Range& r = source_of(i);
  return (merged - r.offset - r.pivot) / r.scale + r.pivot;
}

DonorSources merge_donors(const PointCloud& input, const HoleDetectionResult& holes,
                          std::span<const Donor> donors, const DonorOptions& options) {
  SCANMEND_CHECK(options.scale > 0, "donors: scale must be positive");
  DonorSources s;
  const std::size_t n_in = input.size();
  s.cloud.positions = input.positions;
  s.cloud.source_index.resize(n_in);
  for (Index i = 0; i < n_in; ++i)
    s.cloud.source_index[i] = input.source_index_of(i);
  const bool colored = input.has_colors();
  if (colored) s.cloud.colors = input.colors;
  s.holes = holes;
  // The input's oriented normals: the detector's, else the file's; zeros are estimated by the
  // preparation (on the merged graph, whose input rows only hold input points).
  if (holes.oriented_normals.size() != n_in)
    s.holes.oriented_normals =
        input.has_normals() ? input.normals : std::vector<Vec3f>(n_in, Vec3f::Zero());
  s.ranges.push_back({"input", 0, Index(n_in), Vec3f::Zero(), Vec3f::Zero(), 1.0f});

  // Each donor goes beyond everything placed so far along x, a gap of the largest diagonal
  // away: farther than any neighbourhood or candidate patch reaches.
  Eigen::AlignedBox3f placed = bounding_box(input);
  float gap = placed.diagonal().norm();
  for (const Donor& d : donors) {
    SCANMEND_CHECK(d.cloud != nullptr, "donors: null cloud");
    gap = std::max(gap, options.scale * bounding_box(*d.cloud).diagonal().norm());
  }
  for (const Donor& d : donors) {
    const PointCloud& dc = *d.cloud;
    if (dc.size() < 4)
      throw InputError(d.name + ": donor has " + std::to_string(dc.size()) +
                       " points (at least 4 needed)");
    DonorSources::Range r;
    r.name = d.name;
    r.scale = options.scale;
    r.pivot = centroid(dc.positions);
    r.begin = Index(s.cloud.size());
    Eigen::AlignedBox3f own;
    for (const Vec3f& p : dc.positions)
      own.extend(r.scale * (p - r.pivot) + r.pivot);
    r.offset = Vec3f(placed.max().x() + gap - own.min().x(), placed.min().y() - own.min().y(),
                     placed.min().z() - own.min().z());
    const std::vector<Vec3f> normals = donor_normals(dc);
    for (Index i = 0; i < dc.size(); ++i) {
      const Vec3f p = r.scale * (dc.positions[i] - r.pivot) + r.pivot + r.offset;
      s.cloud.positions.push_back(p);
      placed.extend(p);
      s.cloud.source_index.push_back(dc.source_index_of(i));
      s.holes.oriented_normals.push_back(normals[i]);
      if (colored) s.cloud.colors.push_back(dc.has_colors() ? dc.colors[i] : Vec3f::Constant(0.5f));
    }
    r.end = Index(s.cloud.size());
    s.ranges.push_back(r);
  }
  if (options.donor_only) {
    std::vector<Index>& b = s.holes.border;
    b.reserve(b.size() + n_in);
    for (Index i = 0; i < n_in; ++i)
      b.push_back(i);
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
  }
  return s;
}

FillResult fill_holes_with_donors(const PointCloud& input, const HoleDetectionResult& holes,
                                  std::span<const Donor> donors, const FillOptions& options,
                                  const DonorOptions& donor_options, DonorSources* sources) {
  DonorSources local;
  DonorSources& s = sources ? *sources : local;
  s = merge_donors(input, holes, donors, donor_options);
  FillResult result = fill_holes(s.cloud, s.holes, options);
  if (!result.input_normals.empty()) result.input_normals.resize(input.size());  // donors' last
  return result;
}

namespace {

// Names the source of one candidate and gives its centre in that source's coordinates.
void annotate(nlohmann::json& j, const Candidate& c, const DonorSources& s) {
  if (!j.is_object()) return;
  const Vec3f own = s.own_position(c.center_index, c.center);
  j["source"] = s.source_of(c.center_index).name;
  j["center"] = {own.x(), own.y(), own.z()};
}

void annotate_list(nlohmann::json& a, const std::vector<Candidate>& list, const DonorSources& s) {
  for (std::size_t k = 0; k < list.size() && k < a.size(); ++k)
    annotate(a[k], list[k], s);
}

}  // namespace

nlohmann::json donor_fill_report_to_json(const FillResult& result, const DonorSources& s) {
  nlohmann::json j = fill_report_to_json(result, s.cloud);
  nlohmann::json& holes = j["holes"];
  for (std::size_t h = 0; h < result.holes.size() && h < holes.size(); ++h) {
    const HoleFillReport& rep = result.holes[h];
    nlohmann::json& jh = holes[h];
    if (rep.geometry.used && rep.geometry.rank >= 0)
      annotate(jh["geometry_patch"], rep.geometry.candidate, s);
    if (rep.color.used && rep.color.rank >= 0) annotate(jh["color_patch"], rep.color.candidate, s);
    annotate_list(jh["top_geometry"], rep.top_geometry, s);
    annotate_list(jh["top_color"], rep.top_color, s);
  }
  nlohmann::json sources = nlohmann::json::array();
  for (const DonorSources::Range& r : s.ranges)
    sources.push_back({{"name", r.name}, {"points", r.end - r.begin}});
  j["sources"] = sources;
  return j;
}

}  // namespace scanmend
