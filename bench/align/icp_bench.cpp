// ICP on a ~5k- and a ~50k-point bumpy patch moved by 10° and 5 % of its size: point-to-point,
// point-to-plane and coloured ICP (Eq. 12). Counters: iterations, final RMSE.
#include <cmath>
#include <map>
#include <numbers>

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "scanmend/align/colored_icp.h"
#include "scanmend/align/icp.h"
#include "scanmend/align/rigid_transform.h"

namespace scanmend {
namespace {

struct Scene {
  std::vector<Vec3f> target, target_normals, target_colors, source, source_colors;
};

// An n × n grid over 1 × 1 (n = 224: 50 176 points; n = 71: 5 041).
const Scene& scene(int n) {
  static std::map<int, Scene> cache;
  auto [it, inserted] = cache.try_emplace(n);
  if (!inserted) return it->second;
  it->second = [n] {
    Scene s;
    const float h = 1.f / float(n - 1);
    auto height = [](float x, float y) {
      return 0.15f * std::sin(4 * x + 1) * std::cos(3 * y) + 0.1f * std::sin(7 * x * y);
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const float x = h * float(i), y = h * float(j), e = 1e-3f;
        s.target.emplace_back(x, y, height(x, y));
        const float hx = (height(x + e, y) - height(x - e, y)) / (2 * e);
        const float hy = (height(x, y + e) - height(x, y - e)) / (2 * e);
        s.target_normals.push_back(Vec3f(-hx, -hy, 1).normalized());
        s.target_colors.emplace_back(0.5f + 0.4f * std::sin(12 * x), 0.5f + 0.4f * std::sin(9 * y),
                                     0.5f);
      }
    Eigen::Matrix4f M = Eigen::Matrix4f::Identity();
    M.topLeftCorner<3, 3>() =
        Eigen::AngleAxisf(10 * std::numbers::pi_v<float> / 180, Vec3f(0.3f, -0.5f, 1).normalized())
            .matrix();
    M.topRightCorner<3, 1>() = Vec3f(0.05f, -0.03f, 0.02f);
    s.source = transform_points(M.inverse(), s.target);
    s.source_colors = s.target_colors;
    return s;
  }();
  return it->second;
}

void report(benchmark::State& state, const RegistrationResult& r) {
  state.counters["points"] = double(scene(int(state.range(0))).source.size());
  state.counters["iterations"] = r.iterations;
  state.counters["rmse"] = r.inlier_rmse;
}

void BM_IcpPointToPoint(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const KdTree tree(s.target);
  IcpOptions opt;
  opt.convergence.max_iterations = 100;
  RegistrationResult r;
  for (auto _ : state)
    benchmark::DoNotOptimize(r = icp(s.source, tree, Eigen::Matrix4f::Identity(), opt));
  report(state, r);
}
BENCHMARK(BM_IcpPointToPoint)->Arg(71)->Arg(224)->Unit(benchmark::kMillisecond);

void BM_IcpPointToPlane(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  const KdTree tree(s.target);
  IcpOptions opt;
  opt.metric = IcpMetric::PointToPlane;
  RegistrationResult r;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        r = icp(s.source, tree, Eigen::Matrix4f::Identity(), opt, s.target_normals));
  report(state, r);
}
BENCHMARK(BM_IcpPointToPlane)->Arg(71)->Arg(224)->Unit(benchmark::kMillisecond);

void BM_ColoredIcp(benchmark::State& state) {
  const Scene& s = scene(int(state.range(0)));
  ColoredIcpOptions opt;
  opt.convergence.max_iterations = 100;
  RegistrationResult r;
  for (auto _ : state)
    benchmark::DoNotOptimize(r = colored_icp(s.source, s.source_colors, s.target, s.target_colors,
                                             Eigen::Matrix4f::Identity(), opt));
  report(state, r);
}
BENCHMARK(BM_ColoredIcp)->Arg(71)->Arg(224)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
