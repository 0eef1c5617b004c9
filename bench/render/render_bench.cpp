// Wall time of render_points at the report's size (1024 × 768) on a million points, with and
// without normals, and of PNG encoding.

#include <cmath>
#include <numbers>

#include <benchmark/benchmark.h>

#include "scanmend/render/png.h"
#include "scanmend/render/render_points.h"
#include "surface_sample.h"

namespace scanmend {
namespace {

// A Fibonacci sphere with normals (same lattice as the tests' fixture).
PointCloud sphere(std::size_t n) {
  PointCloud c;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (double(i) + 0.5) / double(n);
    const double rxy = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3f u(float(rxy * std::cos(golden * i)), float(rxy * std::sin(golden * i)), float(z));
    c.positions.push_back(u);
    c.normals.push_back(u);
  }
  return c;
}

const PointCloud& dragon() {
  static const bench::SurfaceSample sample = bench::sample_benchmark_surface();
  return sample.cloud;
}

void report(benchmark::State& state, const RenderResult& r, std::size_t points) {
  state.counters["points"] = double(points);
  state.counters["radius_px"] = r.point_radius_px;
  state.counters["filled_px"] = double(r.filled_pixels);
  state.counters["adapted"] = double(r.adapted_points);
}

void BM_RenderDragon1M(benchmark::State& state) {
  const PointCloud& cloud = dragon();
  RenderOptions o;
  o.supersampling = int(state.range(0));
  RenderResult r;
  for (auto _ : state)
    r = render_points(cloud, o);
  report(state, r, cloud.size());
  state.SetLabel("no normals (depth-image shading)");
}
BENCHMARK(BM_RenderDragon1M)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderSphere(benchmark::State& state) {
  const PointCloud cloud = sphere(std::size_t(state.range(0)));
  RenderOptions o;
  RenderResult r;
  for (auto _ : state)
    r = render_points(cloud, o);
  report(state, r, cloud.size());
  state.SetLabel("normals");
}
BENCHMARK(BM_RenderSphere)
    ->Arg(100'000)
    ->Arg(1'000'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EncodePng(benchmark::State& state) {
  const RenderResult r = render_points(sphere(100'000));
  std::size_t bytes = 0;
  for (auto _ : state)
    bytes = encode_png(r.image).size();
  state.counters["bytes"] = double(bytes);
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace scanmend

BENCHMARK_MAIN();
