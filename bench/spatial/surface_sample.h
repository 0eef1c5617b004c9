#pragma once
// The benchmarks' input: a million points sampled from a real surface, the same every run, so
// that scanmend and its peers (bench/peers/open3d_normals.py) time the same points.

#include <cstdint>
#include <string>

#include "scanmend/core/point_cloud.h"

namespace scanmend::bench {

struct SurfaceSample {
  PointCloud cloud;    ///< #P positions (no normals)
  std::string source;  ///< what was sampled, for the benchmark label
};

/// `count` points sampled uniformly by area (deterministic seed) from the triangles of
/// dragon.ply, in the order of the triangles they fell on, in $SCANMEND_DATA (or the build's
/// default data folder). When the file is absent, a synthetic closed bumpy sphere is sampled
/// instead and `source` says so.
SurfaceSample sample_benchmark_surface(std::size_t count = 1'000'000, std::uint64_t seed = 2006);

/// Puts the points in a random order (deterministic): the worst case for memory locality.
void shuffle_points(PointCloud& cloud, std::uint64_t seed = 1);

}  // namespace scanmend::bench
