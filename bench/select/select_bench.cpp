// Candidate ranking for one hole of radius 8 spacings on a 316 × 316 (~100k-point) height field
// with a repeated relief and a colour pattern: the full pipeline (signatures at 24 rotations,
// dense re-ranking at 48 alignments × 3 turns, translation refinement) and the paper's
// signature ranking alone. Curvatures (normal voting) and the kNN graph are set up once.
#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "scanmend/select/principal_curvatures.h"
#include "scanmend/select/rank_candidates.h"
#include "scanmend/spatial/kd_tree.h"
#include "scanmend/spatial/knn_graph.h"

namespace scanmend {
namespace {

float relief(float x, float y) {
  const float p = 24.f;
  const float ax = std::remainder(x - 6.f, p), ay = std::remainder(y - 7.f, p);
  const float a = 0.866f * ax + 0.5f * ay, b = -0.5f * ax + 0.866f * ay;
  const float bx = std::remainder(x - 6.f, p), by = std::remainder(y - 16.f, p);
  return 2.f * std::exp(-(a * a / (2 * 16.f) + b * b / (2 * 4.f))) +
         1.2f * std::exp(-(bx * bx + by * by) / (2 * 5.f));
}

struct Scene {
  PointCloud cloud;
  std::unique_ptr<KdTree> tree;
  KnnGraph graph;
  PrincipalCurvatures curvatures;
  std::vector<std::uint8_t> excluded;
  HoleRegion hole;
  SelectContext ctx;
};

// Built in place: the context points into the scene.
void build_scene(Scene& s, float r) {
  const int n = 316;
  const float cx = 150.5f, cy = 160.5f;
  const float e = 0.01f;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const float x = float(i), y = float(j);
      if (std::hypot(x - cx, y - cy) < r) continue;
      s.cloud.positions.emplace_back(x, y, relief(x, y));
      const float hx = (relief(x + e, y) - relief(x - e, y)) / (2 * e);
      const float hy = (relief(x, y + e) - relief(x, y - e)) / (2 * e);
      s.cloud.normals.push_back(Vec3f(-hx, -hy, 1.f).normalized());
      const float t = 2 * float(std::numbers::pi) * (0.94f * x + 0.34f * y) / 14.f;
      s.cloud.colors.emplace_back(0.5f + 0.3f * std::sin(t) + 0.15f * std::sin(2 * t + 0.7f),
                                  0.4f + 0.2f * std::sin(t + 2.f), 0.5f);
    }
  s.tree = std::make_unique<KdTree>(s.cloud.positions);
  s.graph = build_knn_graph(*s.tree, 8);
  s.curvatures = estimate_principal_curvatures(s.cloud, *s.tree);
  s.hole.center = Vec3f(cx, cy, relief(cx, cy));
  s.hole.radius = r;
  s.excluded.assign(s.cloud.size(), 0);
  for (Index i = 0; i < s.cloud.size(); ++i) {
    const Vec3f& p = s.cloud.positions[i];
    const float d = std::hypot(p.x() - cx, p.y() - cy);
    if (d < r + 1.5f) s.hole.boundary.push_back(i), s.excluded[i] = 1;
    if (p.x() < 1.5f || p.y() < 1.5f || p.x() > n - 2.5f || p.y() > n - 2.5f) s.excluded[i] = 1;
  }
  s.ctx.tree = s.tree.get();
  s.ctx.graph = &s.graph;
  s.ctx.k1 = s.curvatures.k1;
  s.ctx.k2 = s.curvatures.k2;
  s.ctx.excluded = s.excluded;
  s.ctx.spacing = 1.f;
}

struct SceneHolder {
  explicit SceneHolder(float r) { build_scene(scene, r); }
  Scene scene;
};

const Scene& scene() {
  static const SceneHolder h(8.f);
  return h.scene;
}

// A hole of radius 4 on the same surface: ~50 k centres at the fine cover's pitch.
const Scene& small_hole_scene() {
  static const SceneHolder h(4.f);
  return h.scene;
}

void run(benchmark::State& state, bool dense, const Scene& s = scene(),
         std::size_t max_centers = CandidateOptions{}.max_centers) {
  CandidateOptions opt;
  opt.dense_rerank = dense;
  opt.max_centers = max_centers;
  CandidateRanking r;
  for (auto _ : state) {
    r = rank_candidates(s.cloud, s.ctx, s.hole, opt);
    benchmark::DoNotOptimize(r.geometry.data());
  }
  state.counters["points"] = double(s.cloud.size());
  state.counters["centers"] = double(r.centers);
  state.counters["evaluated"] = double(r.evaluated);
  if (!r.geometry.empty()) {
    state.counters["best_geometry_distance"] = r.geometry.front().dense_distance;
    // Lattice offset of the chosen centre from the hole's (0 = a translated copy).
    const float p = 24.f;
    state.counters["best_geometry_offset"] =
        std::hypot(std::remainder(r.geometry.front().center.x() - s.hole.center.x(), p),
                   std::remainder(r.geometry.front().center.y() - s.hole.center.y(), p));
  }
}

void BM_RankCandidatesDense(benchmark::State& state) {
  run(state, true);
}
void BM_RankCandidatesSignatureOnly(benchmark::State& state) {
  run(state, false);
}

// A small hole: the cover capped at max_centers (default) against the full fine cover.
void BM_RankCandidatesSmallHoleCapped(benchmark::State& state) {
  run(state, true, small_hole_scene());
}
void BM_RankCandidatesSmallHoleFullCover(benchmark::State& state) {
  run(state, true, small_hole_scene(), 0);
}

// Every case: three timed iterations, wall clock, CPU of the whole process.
void timed(benchmark::internal::Benchmark* b) {
  b->Unit(benchmark::kMillisecond)->Iterations(3)->MeasureProcessCPUTime()->UseRealTime();
}

BENCHMARK(BM_RankCandidatesDense)->Apply(timed);
BENCHMARK(BM_RankCandidatesSignatureOnly)->Apply(timed);
BENCHMARK(BM_RankCandidatesSmallHoleCapped)->Apply(timed);
BENCHMARK(BM_RankCandidatesSmallHoleFullCover)->Apply(timed);

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
