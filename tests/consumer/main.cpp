// Builds against the installed package: reads a scan, finds its spacing, writes it back.
#include <cstdio>

#include "scanmend/io/ply.h"
#include "scanmend/io/read_point_cloud.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/spacing.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer INPUT OUTPUT\n");
    return 1;
  }
  const scanmend::ReadResult read = scanmend::read_point_cloud(argv[1]);
  const scanmend::KdTree tree(read.cloud.positions);
  const scanmend::SpacingStats spacing = scanmend::estimate_spacing(tree);
  scanmend::write_ply(argv[2], read.cloud);
  std::printf("%zu points, mean spacing %g\n", read.cloud.size(), double(spacing.mean_nn));
  return read.cloud.empty() || !(spacing.mean_nn > 0) ? 1 : 0;
}
