#pragma once
// The serve tests' scene: the repository's sample (samples/chameleon_holes.ply, 4299 coloured
// points, three punched holes listed in samples/chameleon_holes.json) in a ServeApp, and small
// helpers to call its handlers.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scanmend/detect/holes_json.h"
#include "scanmend/io/read_point_cloud.h"
#include "scanmend/serve/serve_app.h"
#include "support/data_path.h"

namespace scanmend::test {

inline std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// The page's assets as the tests see them: one page at "/" and "/index.html".
inline const WebAsset* fake_asset(std::string_view path) {
  static const unsigned char page[] = "<!doctype html><title>scanmend</title>";
  static const WebAsset index{"/index.html", "text/html; charset=utf-8",
                              std::span<const unsigned char>(page, sizeof(page) - 1)};
  return path == "/" || path == "/index.html" ? &index : nullptr;
}

/// A ServeApp on the sample, saving into a fresh temporary folder (empty `output_name`: no
/// --output).
inline std::unique_ptr<ServeApp> make_sample_app(std::filesystem::path* dir_out = nullptr,
                                                 const std::string& output_name = "out.ply") {
  const std::filesystem::path dir = temp_dir("serve");
  if (dir_out) *dir_out = dir;
  ReadResult read = read_point_cloud(SCANMEND_SAMPLE_PLY);
  const HoleDetectionResult holes =
      holes_from_json(read_text(SCANMEND_SAMPLE_HOLES), read.cloud, "sample holes");
  ServeOptions options;
  options.input = SCANMEND_SAMPLE_PLY;
  if (!output_name.empty()) options.output = dir / output_name;
  options.ply_comments = read.diagnostics.comments;
  options.find_asset = fake_asset;
  return std::make_unique<ServeApp>(std::move(read.cloud), holes, std::move(options));
}

inline HttpResponse call(ServeApp& app, const std::string& method, const std::string& path,
                         const std::string& body = "",
                         std::multimap<std::string, std::string> query = {}) {
  HttpRequest r;
  r.method = method;
  r.path = path;
  r.body = body;
  r.query = std::move(query);
  return app.handle(r);
}

/// The JSON body of a response (fails the test when it is not JSON).
inline nlohmann::json body_json(const HttpResponse& r) {
  EXPECT_EQ(r.content_type, "application/json");
  nlohmann::json j = nlohmann::json::parse(r.body, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << r.body;
  return j;
}

/// A /api/select request: a ring of cloud points of radius `r` in the tangent plane around the
/// point farthest from every hole (`seed`), and that point as the seed.
inline nlohmann::json ring_selection(const ServeApp& app, float r, Index* seed_out = nullptr) {
  const PointCloud& cloud = app.cloud();
  Index seed = 0;
  float best = -1;
  for (Index i = 0; i < cloud.size(); i += 7) {
    float d = std::numeric_limits<float>::infinity();
    for (const Hole& h : app.holes().holes)
      d = std::min(d, (cloud.positions[i] - h.center).norm() - h.radius);
    if (d > best) best = d, seed = i;
  }
  if (seed_out) *seed_out = seed;
  const Vec3f c = cloud.positions[seed], n = cloud.normals[seed].normalized();
  const Vec3f u = n.unitOrthogonal(), v = n.cross(u);
  nlohmann::json curve = nlohmann::json::array();
  for (int k = 0; k < 16; ++k) {
    const float a = float(k) * 2.f * 3.14159265f / 16.f;
    const Vec3f target = c + r * (std::cos(a) * u + std::sin(a) * v);
    Index nearest = 0;
    for (Index i = 0; i < cloud.size(); ++i)
      if ((cloud.positions[i] - target).squaredNorm() <
          (cloud.positions[nearest] - target).squaredNorm())
        nearest = i;
    const Vec3f& p = cloud.positions[nearest];
    curve.push_back({p.x(), p.y(), p.z()});
  }
  return {{"curve", curve}, {"seed", {c.x(), c.y(), c.z()}}, {"combine", "replace"}};
}

}  // namespace scanmend::test
