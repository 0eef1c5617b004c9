// Writes the benchmarks' 1M-point input as a binary PLY (positions only), so that
// bench/peers/open3d_normals.py times exactly the points spatial_bench and geometry_bench use.
// Usage: bench_write_sample OUTPUT.ply [COUNT [shuffled]]

#include <cstdio>
#include <cstdlib>
#include <string>

#include "scanmend/io/ply.h"
#include "surface_sample.h"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUTPUT.ply [COUNT [shuffled]]\n", argv[0]);
    return 1;
  }
  const std::size_t count = argc > 2 ? std::stoul(argv[2]) : 1'000'000;
  auto sample = scanmend::bench::sample_benchmark_surface(count);
  if (argc > 3 && std::string(argv[3]) == "shuffled") {
    scanmend::bench::shuffle_points(sample.cloud);
    sample.source += ", shuffled";
  }
  scanmend::PlyWriteOptions options;
  options.comments.push_back("scanmend benchmark input: " + sample.source);
  scanmend::write_ply(argv[1], sample.cloud, options);
  std::printf("%s: %zu points (%s)\n", argv[1], sample.cloud.size(), sample.source.c_str());
  return 0;
}
