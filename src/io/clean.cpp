#include "scanmend/io/clean.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "scanmend/core/error.h"

namespace scanmend {
namespace {

constexpr Index kAbsent = ~Index{0};

std::uint64_t position_hash(const Vec3f& p) {
  // The 12 position bytes, mixed (a 64-bit finaliser after Murmur3's), so that duplicate
  // detection is one hash probe per point instead of a sort.
  std::uint32_t w[3];
  std::memcpy(w, p.data(), sizeof(w));
  std::uint64_t h = (std::uint64_t(w[0]) << 32 | w[1]) * 0x9E3779B97F4A7C15ull;
  h ^= std::uint64_t(w[2]) * 0xC2B2AE3D27D4EB4Full;
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  return h;
}

bool same_bits(const Vec3f& a, const Vec3f& b) {
  return std::memcmp(a.data(), b.data(), 3 * sizeof(float)) == 0;
}

/// For each file point, its index in the cleaned cloud (kAbsent when `finite[i]` is false): a new
/// index for the first point at a position, the first point's index for later bit-identical
/// ones. Returns the number of distinct points.
///
/// Cache-friendly hashing: points are first scattered by the top bits of their position hash into
/// buckets of about 1024 (keeping file order inside each bucket), then each bucket is
/// deduplicated with a small open-addressing table that stays in L1/L2. Bit-identical positions
/// share a hash, hence a bucket, so the first occurrence in file order is found exactly as with
/// one global table, at a fraction of the cache misses. Only duplicates cause random writes.
Index assign_targets(const std::vector<Vec3f>& positions, const std::vector<std::uint8_t>& finite,
                     bool merge, std::vector<Index>& target) {
  const std::size_t n = positions.size();
  target.assign(n, kAbsent);
  Index kept = 0;
  if (!merge) {
    for (std::size_t i = 0; i < n; ++i)
      if (finite[i]) target[i] = kept++;
    return kept;
  }
  const int bits = std::bit_width(n / 1024);  // 2^bits buckets
  const auto bucket_of = [bits](std::uint64_t h) -> std::size_t {
    return bits == 0 ? 0 : std::size_t(h >> (64 - bits));
  };
  std::vector<std::uint32_t> offset((std::size_t(1) << bits) + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (finite[i]) ++offset[bucket_of(position_hash(positions[i])) + 1];
  for (std::size_t b = 1; b < offset.size(); ++b)
    offset[b] += offset[b - 1];

  struct Entry {
    std::uint32_t index;  ///< file point
    std::uint32_t tag;    ///< low hash bits: the slot in the bucket table, and a quick filter
  };
  std::vector<Entry> entries(offset.back());
  {
    std::vector<std::uint32_t> fill(offset.begin(), offset.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (!finite[i]) continue;
      const std::uint64_t h = position_hash(positions[i]);
      entries[fill[bucket_of(h)]++] = {std::uint32_t(i), std::uint32_t(h)};
    }
  }

  // Duplicates: target[i] temporarily holds the file index of the first occurrence.
  // Buckets hold disjoint points, so they can be resolved in any order or in parallel (when the
  // io module is built with OpenMP) with the same result.
  const std::ptrdiff_t buckets = std::ptrdiff_t(offset.size() - 1);
#ifdef _OPENMP
#pragma omp parallel if (n > 200'000)
#endif
  {
    std::vector<std::uint32_t> table;
#ifdef _OPENMP
#pragma omp for schedule(static)
#endif
    for (std::ptrdiff_t b = 0; b < buckets; ++b) {
      const Entry* e = entries.data() + offset[b];
      const std::size_t m = offset[b + 1] - offset[b];
      const std::size_t capacity = std::bit_ceil(std::max<std::size_t>(2 * m, 16));
      const std::uint32_t mask = std::uint32_t(capacity - 1);
      table.assign(capacity, 0);  // 0: empty; else position in the bucket + 1
      for (std::size_t k = 0; k < m; ++k) {
        std::uint32_t s = e[k].tag & mask;
        for (;;) {
          const std::uint32_t t = table[s];
          if (t == 0) {
            table[s] = std::uint32_t(k + 1);
            break;
          }
          const Entry& other = e[t - 1];
          if (other.tag == e[k].tag && same_bits(positions[other.index], positions[e[k].index])) {
            target[e[k].index] = other.index;
            break;
          }
          s = (s + 1) & mask;
        }
      }
    }
  }
  // In file order, a first occurrence gets the next index; a duplicate takes its first
  // occurrence's, which comes earlier and is therefore already final.
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite[i]) continue;
    target[i] = target[i] == kAbsent ? kept++ : target[target[i]];
  }
  return kept;
}

/// Keeps values[i] for the points that start a new cleaned index (target[i] equal to the running
/// count: merged duplicates point back to a smaller index, dropped points to kAbsent).
template <class T>
void compact(std::vector<T>& values, const std::vector<Index>& target) {
  if (values.empty()) return;
  std::size_t k = 0;
  for (std::size_t i = 0; i < target.size(); ++i)
    if (target[i] == k) values[k++] = values[i];
  values.resize(k);
}

void check_sizes(const PointCloud& c, const std::string& name) {
  const std::size_t n = c.size();
  const auto ok = [n](std::size_t m) { return m == 0 || m == n; };
  bool good = ok(c.normals.size()) && ok(c.colors.size()) && ok(c.alpha.size()) &&
              ok(c.source_index.size());
  for (const auto& f : c.fields)
    good = good && f.values.size() == n;
  SCANMEND_CHECK(good, "clean_point_cloud(" + name + "): per-point arrays disagree in size");
}

}  // namespace

void clean_point_cloud(ReadResult& result, const ReadOptions& options, const std::string& name) {
  PointCloud& cloud = result.cloud;
  ReadDiagnostics& diag = result.diagnostics;
  check_sizes(cloud, name);
  const std::size_t n = cloud.size();
  SCANMEND_CHECK(n < std::size_t(kAbsent), "clean_point_cloud: too many points for Index");

  std::vector<std::uint8_t> finite(n);
  std::uint64_t nonfinite = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3f& p = cloud.positions[i];
    finite[i] = is_usable_position(p);
    nonfinite += !finite[i];
  }
  if (nonfinite > 0 && options.nonfinite_is_error) {
    std::size_t i = 0;
    while (finite[i])
      ++i;
    throw InputError(name + ": point " + std::to_string(cloud.source_index_of(Index(i))) +
                     " has a NaN/Inf or out-of-range coordinate (beyond ±1e18; " +
                     std::to_string(nonfinite) + " such points; such points are refused)");
  }
  if (nonfinite == n)
    throw InputError(name + (n == 0 ? ": contains no points" : ": contains no finite point"));

  // target[i]: index in the cleaned cloud of file point i (or of the point it merges into).
  std::vector<Index> target;
  const Index kept = assign_targets(cloud.positions, finite, options.merge_duplicates, target);
  const std::uint64_t merged = n - nonfinite - kept;

  // Source indices compose with any the reader already set (e.g. after its own filtering).
  if (cloud.source_points == 0) cloud.source_points = std::int64_t(n);
  if (cloud.source_index.empty()) {
    cloud.source_index.resize(n);
    for (std::size_t i = 0; i < n; ++i)
      cloud.source_index[i] = std::int64_t(i);
  }
  if (kept != n) {
    compact(cloud.positions, target);
    compact(cloud.normals, target);
    compact(cloud.colors, target);
    compact(cloud.alpha, target);
    compact(cloud.source_index, target);
    for (auto& f : cloud.fields)
      compact(f.values, target);
  }

  std::uint64_t dropped_faces = 0;
  std::size_t t_out = 0;
  for (std::size_t t = 0; t < cloud.triangles.size(); ++t) {
    const auto& tri = cloud.triangles[t];
    std::array<Index, 3> r{};
    bool keep = true;
    for (int c = 0; c < 3; ++c) {
      if (tri[c] >= n)
        throw InputError(name + ": face " + std::to_string(t) + " refers to vertex " +
                         std::to_string(tri[c]) + " but the file has " + std::to_string(n) +
                         " vertices");
      r[c] = target[tri[c]];
      keep = keep && r[c] != kAbsent;
    }
    keep = keep && r[0] != r[1] && r[1] != r[2] && r[0] != r[2];
    if (keep)
      cloud.triangles[t_out++] = r;
    else
      ++dropped_faces;
  }
  cloud.triangles.resize(t_out);

  diag.dropped_nonfinite += nonfinite;
  diag.merged_duplicates += merged;
  diag.dropped_faces += dropped_faces;
  if (nonfinite)
    diag.warnings.push_back(name + ": dropped " + std::to_string(nonfinite) +
                            " points with a NaN/Inf or out-of-range (beyond ±1e18) coordinate");
  if (merged)
    diag.warnings.push_back(name + ": merged " + std::to_string(merged) +
                            " points at exactly the position of an earlier point");
  if (dropped_faces)
    diag.warnings.push_back(name + ": dropped " + std::to_string(dropped_faces) +
                            " faces that lost a corner or became degenerate");
}

}  // namespace scanmend
