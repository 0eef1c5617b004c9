#include "scanmend/core/point_cloud.h"

#include <algorithm>
#include <string>

#include "scanmend/core/error.h"

namespace scanmend {

std::size_t scalar_size(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
    case ScalarType::UInt8:
      return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16:
      return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32:
      return 4;
    case ScalarType::Float64:
      return 8;
  }
  return 0;
}

const char* scalar_name(ScalarType type) {
  switch (type) {
    case ScalarType::Int8:
      return "char";
    case ScalarType::UInt8:
      return "uchar";
    case ScalarType::Int16:
      return "short";
    case ScalarType::UInt16:
      return "ushort";
    case ScalarType::Int32:
      return "int";
    case ScalarType::UInt32:
      return "uint";
    case ScalarType::Float32:
      return "float";
    case ScalarType::Float64:
      return "double";
  }
  return "?";
}

std::int64_t PointCloud::source_point_count() const {
  std::int64_t n = std::max<std::int64_t>(source_points, std::int64_t(size()));
  for (std::int64_t s : source_index)
    n = std::max(n, s + 1);
  return n;
}

ScalarField* PointCloud::find_field(std::string_view name) {
  for (auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

const ScalarField* PointCloud::find_field(std::string_view name) const {
  for (const auto& f : fields)
    if (f.name == name) return &f;
  return nullptr;
}

ScalarField& PointCloud::add_field(std::string name, ScalarType type, double fill) {
  ScalarField* existing = find_field(name);
  if (!existing) existing = &fields.emplace_back();
  existing->name = std::move(name);
  existing->type = type;
  existing->values.assign(size(), fill);
  return *existing;
}

void PointCloud::validate() const {
  const std::size_t n = size();
  SCANMEND_CHECK(normals.empty() || normals.size() == n, "normals must be empty or one per point");
  SCANMEND_CHECK(colors.empty() || colors.size() == n, "colors must be empty or one per point");
  SCANMEND_CHECK(alpha.empty() || alpha.size() == n, "alpha must be empty or one per point");
  SCANMEND_CHECK(source_index.empty() || source_index.size() == n,
                 "source_index must be empty or one per point");
  for (const auto& f : fields)
    SCANMEND_CHECK(f.values.size() == n, "field '" + f.name + "' must have one value per point");
  for (const auto& t : triangles)
    SCANMEND_CHECK(t[0] < n && t[1] < n && t[2] < n, "triangle index out of range");
}

Eigen::AlignedBox3f bounding_box(const PointCloud& cloud) {
  Eigen::AlignedBox3f box;
  for (const auto& p : cloud.positions)
    box.extend(p);
  return box;
}

Vec3f centroid(std::span<const Vec3f> points) {
  Vec3d c = Vec3d::Zero();
  for (const Vec3f& q : points)
    c += q.cast<double>();
  return (c / double(std::max<std::size_t>(points.size(), 1))).cast<float>();
}

PointCloud select_points(const PointCloud& cloud, std::span<const Index> indices) {
  PointCloud out;
  const auto pick = [&](const auto& src, auto& dst) {
    if (src.empty()) return;
    dst.reserve(indices.size());
    for (Index i : indices)
      dst.push_back(src[i]);
  };
  for (Index i : indices)
    SCANMEND_CHECK(i < cloud.size(), "select_points: index out of range");
  pick(cloud.positions, out.positions);
  pick(cloud.normals, out.normals);
  pick(cloud.colors, out.colors);
  pick(cloud.alpha, out.alpha);
  for (const auto& f : cloud.fields) {
    ScalarField g{f.name, f.type, {}};
    pick(f.values, g.values);
    out.fields.push_back(std::move(g));
  }
  out.source_index.reserve(indices.size());
  for (Index i : indices)
    out.source_index.push_back(cloud.source_index_of(i));
  out.source_points = cloud.source_point_count();
  if (!cloud.triangles.empty()) {
    constexpr Index kAbsent = ~Index{0};
    std::vector<Index> remap(cloud.size(), kAbsent);
    for (std::size_t k = 0; k < indices.size(); ++k)
      remap[indices[k]] = Index(k);
    for (const auto& t : cloud.triangles) {
      const std::array<Index, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
      if (r[0] != kAbsent && r[1] != kAbsent && r[2] != kAbsent) out.triangles.push_back(r);
    }
  }
  return out;
}

void append_points(PointCloud& head, const PointCloud& tail) {
  const std::size_t n0 = head.size(), n1 = tail.size();
  const auto merge = [&](auto& dst, const auto& src, auto fill) {
    if (dst.empty() && src.empty()) return;
    dst.resize(n0, fill);
    if (src.empty())
      dst.resize(n0 + n1, fill);
    else
      dst.insert(dst.end(), src.begin(), src.end());
  };
  if (!head.source_index.empty() || !tail.source_index.empty()) {
    // New points have no source vertex: -1 marks them.
    if (head.source_index.empty())
      for (std::size_t i = 0; i < n0; ++i)
        head.source_index.push_back(std::int64_t(i));
    if (tail.source_index.empty())
      head.source_index.resize(n0 + n1, -1);
    else
      head.source_index.insert(head.source_index.end(), tail.source_index.begin(),
                               tail.source_index.end());
  }
  merge(head.normals, tail.normals, Vec3f::Zero().eval());
  merge(head.colors, tail.colors, Vec3f::Constant(0.5f).eval());
  merge(head.alpha, tail.alpha, 1.0f);
  for (const auto& f : tail.fields)
    if (!head.find_field(f.name)) head.add_field(f.name, f.type, 0.0);
  for (auto& f : head.fields) {
    const ScalarField* g = tail.find_field(f.name);
    f.values.resize(n0);
    if (g)
      f.values.insert(f.values.end(), g->values.begin(), g->values.end());
    else
      f.values.resize(n0 + n1, 0.0);
  }
  for (const auto& t : tail.triangles)
    head.triangles.push_back({Index(t[0] + n0), Index(t[1] + n0), Index(t[2] + n0)});
  head.positions.insert(head.positions.end(), tail.positions.begin(), tail.positions.end());
}

}  // namespace scanmend
