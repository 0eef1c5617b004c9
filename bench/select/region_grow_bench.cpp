// Ball growth over a kNN graph, the selector's hot loop (docs/select.md, "Speed"): 2000 balls of
// about 2000 points each (the dragon's coarse selection cloud holds 25k-76k points and its balls
// ~1900 on average) on 80k points sampled from dragon.ply, 10-NN graph. Variants: the graph in
// the sample's own order (triangle order, like a mesh's vertex order), the same graph renumbered
// in the kd-tree's leaf order (BallGraph), and both on a shuffled copy (the worst case for
// memory locality). Counter: points grown per second.
#include <benchmark/benchmark.h>

#include "scanmend/select/ball_graph.h"
#include "scanmend/select/region_grow.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"
#include "scanmend/spatial/spacing.h"
#include "surface_sample.h"

namespace scanmend {
namespace {

struct Scene {
  PointCloud cloud;
  std::unique_ptr<KdTree> tree;
  KnnGraph graph;
  BallGraph balls;
  float radius = 0;
  std::string source;
};

Scene make_scene(bool shuffled) {
  bench::SurfaceSample sample = bench::sample_benchmark_surface(80'000);
  Scene s;
  s.source = sample.source;
  s.cloud = std::move(sample.cloud);
  if (shuffled) bench::shuffle_points(s.cloud);
  s.tree = std::make_unique<KdTree>(s.cloud.positions);
  s.graph = build_knn_graph(*s.tree, 10);
  s.balls = make_ball_graph(s.graph, s.cloud.positions, s.tree->leaf_order());
  // π r² / s² ≈ 2000 points per ball.
  s.radius = estimate_spacing(*s.tree).median_kth * 15.f;
  return s;
}

const Scene& scene(bool shuffled) {
  static const Scene plain = make_scene(false);
  static const Scene mixed = make_scene(true);
  return shuffled ? mixed : plain;
}

void run(benchmark::State& state, bool shuffled, bool renumbered) {
  const Scene& s = scene(shuffled);
  RegionGrower grower(s.cloud.size());
  std::vector<Index> ball;
  std::int64_t grown = 0;
  for (auto _ : state) {
    for (Index c = 0; c < s.cloud.size(); c += 40) {
      ball.clear();
      if (renumbered) {
        grower.grow_ball(s.balls, s.balls.renumbered[c], s.cloud.positions[c], s.radius, ball);
      } else {
        grower.grow_ball(s.graph, c, s.cloud.positions, s.cloud.positions[c], s.radius, ball);
      }
      grown += std::int64_t(ball.size());
    }
    benchmark::DoNotOptimize(ball.data());
  }
  state.SetLabel(s.source);
  state.counters["points/s"] = benchmark::Counter(double(grown), benchmark::Counter::kIsRate);
  state.counters["ball"] = double(grown) / double(state.iterations()) / double(s.cloud.size() / 40);
}

void BM_GrowBallOwnOrder(benchmark::State& state) {
  run(state, false, false);
}
void BM_GrowBallRenumbered(benchmark::State& state) {
  run(state, false, true);
}
void BM_GrowBallShuffled(benchmark::State& state) {
  run(state, true, false);
}
void BM_GrowBallShuffledRenumbered(benchmark::State& state) {
  run(state, true, true);
}

BENCHMARK(BM_GrowBallOwnOrder)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowBallRenumbered)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowBallShuffled)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GrowBallShuffledRenumbered)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
