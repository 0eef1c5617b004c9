// The hole-filling pipeline on a repeated-relief height field (100 × 100 unit grid, one hole of
// radius 5): context fill (selection, ICP, warp, resampling) and the smooth fallback, end to
// end. Counters: points added, warp CG iterations.
#include <cmath>

#include <benchmark/benchmark.h>

#include "scanmend/fill/fill_holes.h"

namespace scanmend {
namespace {

float relief(float x, float y) {
  const float ax = std::remainder(x - 6.f, 20.f), ay = std::remainder(y - 7.f, 20.f);
  const float bx = std::remainder(x - 6.f, 20.f), by = std::remainder(y - 14.f, 20.f);
  return 1.5f * std::exp(-(ax * ax + ay * ay) / 18.f) + std::exp(-(bx * bx + by * by) / 8.f);
}

struct Scene {
  PointCloud cloud;
  HoleDetectionResult holes;
};

const Scene& scene() {
  static const Scene s = [] {
    Scene out;
    PointCloud full;
    for (int j = 0; j < 100; ++j)
      for (int i = 0; i < 100; ++i) {
        const float x = float(i), y = float(j), e = 0.05f;
        full.positions.emplace_back(x, y, relief(x, y));
        const float hx = (relief(x + e, y) - relief(x - e, y)) / (2 * e);
        const float hy = (relief(x, y + e) - relief(x, y - e)) / (2 * e);
        full.normals.push_back(Vec3f(-hx, -hy, 1.f).normalized());
      }
    std::vector<Index> keep;
    for (Index i = 0; i < full.size(); ++i)
      if (std::hypot(full.positions[i].x() - 46.f, full.positions[i].y() - 47.f) >= 5.f)
        keep.push_back(i);
    out.cloud = select_points(full, keep);
    Hole h;
    h.center = Vec3f(46.f, 47.f, relief(46.f, 47.f));
    h.radius = 5.f;
    for (Index i = 0; i < out.cloud.size(); ++i) {
      const Vec3f& p = out.cloud.positions[i];
      if (std::hypot(p.x() - 46.f, p.y() - 47.f) < 6.2f) h.boundary.push_back(i);
      if (p.x() < 1.5f || p.x() > 97.5f || p.y() < 1.5f || p.y() > 97.5f)
        out.holes.border.push_back(i);
    }
    out.holes.holes.push_back(h);
    return out;
  }();
  return s;
}

void BM_Fill(benchmark::State& state) {
  FillOptions opt;
  opt.method = state.range(0) ? FillMethod::Context : FillMethod::Smooth;
  FillResult r;
  for (auto _ : state) {
    r = fill_holes(scene().cloud, scene().holes, opt);
    benchmark::DoNotOptimize(r.added.positions.data());
  }
  state.counters["added"] = double(r.added.size());
  state.counters["cg_iterations"] = r.holes.empty() ? 0 : r.holes[0].cg_iterations;
}
BENCHMARK(BM_Fill)->Arg(1)->Arg(0)->ArgNames({"context"})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scanmend
BENCHMARK_MAIN();
