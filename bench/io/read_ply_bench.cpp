// Reading a 1M-point binary little-endian PLY with float x y z and uchar colour (the issue's
// target: >= 200 MB/s on the 2-core reference machine). The file is written by the benchmark
// itself from a deterministic cloud, so every run reads the same bytes.

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include <benchmark/benchmark.h>

#include "scanmend/io/ply.h"

namespace {

using namespace scanmend;

/// A deterministic 1M-point cloud: a wavy height field with a little jitter (no duplicates),
/// coloured by height.
PointCloud make_cloud(std::size_t n) {
  PointCloud c;
  c.positions.resize(n);
  c.colors.resize(n);
  std::mt19937 rng(2006);
  std::uniform_real_distribution<float> jitter(-0.25f, 0.25f);
  const std::size_t side = static_cast<std::size_t>(std::ceil(std::sqrt(double(n))));
  for (std::size_t i = 0; i < n; ++i) {
    const float u = float(i % side) + jitter(rng), v = float(i / side) + jitter(rng);
    const float h = 10.f * std::sin(u * 0.01f) * std::cos(v * 0.013f);
    c.positions[i] = Vec3f(u * 0.001f, v * 0.001f, h * 0.001f);
    const float t = 0.5f + 0.05f * h;
    c.colors[i] = Vec3f(t, 1.f - t, 0.5f * t);
  }
  return c;
}

/// The benchmark file, written once and removed at exit.
struct BenchFile {
  std::filesystem::path path;
  std::uintmax_t size = 0;
  explicit BenchFile(PlyFormat format, std::size_t points, const char* tag) {
    path = std::filesystem::temp_directory_path() /
           ("scanmend-bench-" + std::string(tag) + "-" + std::to_string(::getpid()) + ".ply");
    PlyWriteOptions options;
    options.format = format;
    write_ply(path, make_cloud(points), options);
    size = std::filesystem::file_size(path);
  }
  ~BenchFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

const BenchFile& binary_file() {
  static const BenchFile file(PlyFormat::BinaryLittleEndian, 1'000'000, "binary");
  return file;
}

void BM_ReadPlyBinaryColour1M(benchmark::State& state) {
  const BenchFile& file = binary_file();
  std::size_t points = 0;
  for (auto _ : state) {
    ReadResult r = read_ply(file.path);
    points = r.cloud.size();
    benchmark::DoNotOptimize(r.cloud.positions.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(file.size));
  state.counters["points"] = double(points);
  state.counters["file_MB"] = double(file.size) / 1e6;
}
BENCHMARK(BM_ReadPlyBinaryColour1M)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadPlyBinaryColour1MNoMerge(benchmark::State& state) {
  // The same read without the duplicate merge, to show what the hash pass costs.
  const BenchFile& file = binary_file();
  ReadOptions options;
  options.merge_duplicates = false;
  for (auto _ : state) {
    ReadResult r = read_ply(file.path, options);
    benchmark::DoNotOptimize(r.cloud.positions.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(file.size));
}
BENCHMARK(BM_ReadPlyBinaryColour1MNoMerge)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ReadPlyAsciiColour100k(benchmark::State& state) {
  static const BenchFile file(PlyFormat::Ascii, 100'000, "ascii");
  for (auto _ : state) {
    ReadResult r = read_ply(file.path);
    benchmark::DoNotOptimize(r.cloud.positions.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(file.size));
}
BENCHMARK(BM_ReadPlyAsciiColour100k)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EncodePlyBinaryColour1M(benchmark::State& state) {
  const PointCloud cloud = make_cloud(1'000'000);
  std::size_t bytes = 0;
  for (auto _ : state) {
    const auto out = encode_ply(cloud);
    bytes = out.size();
    benchmark::DoNotOptimize(out.data());
  }
  state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}
BENCHMARK(BM_EncodePlyBinaryColour1M)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
