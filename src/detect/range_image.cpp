#include "scanmend/detect/range_image.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace scanmend {
namespace {

float median_of(std::vector<float>& v) {
  std::nth_element(v.begin(), v.begin() + long(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The lattice offset of one axis and how tightly the values sit on it: the phase and length of
// the mean of exp(2πi a / pitch).
struct Phase {
  double offset = 0;
  double coherence = 0;
};

Phase lattice_phase(std::span<const Vec3f> uv, int axis, double pitch) {
  double c = 0, s = 0;
  const double w = 2 * std::numbers::pi / pitch;
  for (const Vec3f& p : uv) {
    c += std::cos(w * double(p[axis]));
    s += std::sin(w * double(p[axis]));
  }
  const double n = double(uv.size());
  return {std::atan2(s, c) / w, std::hypot(c, s) / n};
}

}  // namespace

std::optional<RangeImage> recover_range_image(std::span<const Vec3f> pts, const KnnGraph& graph,
                                              const RangeImageOptions& options) {
  const std::size_t n = pts.size();
  if (n < options.min_points || graph.size() != n || graph.k == 0) return std::nullopt;
  // Cheap rejections first: a frame lies entirely in front of its camera.
  std::vector<Vec3f> uv(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(pts[i].z() > 0)) return std::nullopt;
    uv[i] = Vec3f(pts[i].x() / pts[i].z(), pts[i].y() / pts[i].z(), 0);
  }
  // The pitch of each axis: the median step to the nearest neighbour lying along that axis in
  // the image (3-D neighbours of a frame's point are mostly its pixel neighbours).
  std::vector<float> along_u, along_v;
  const std::size_t stride = std::max<std::size_t>(1, n / 20000);
  for (std::size_t i = 0; i < n; i += stride) {
    float best_u = 0, best_v = 0;
    for (const Index j : graph.neighbors(Index(i))) {
      const float du = std::abs(uv[j].x() - uv[i].x()), dv = std::abs(uv[j].y() - uv[i].y());
      if (du > 0 && dv < 0.25f * du && (best_u == 0 || du < best_u)) best_u = du;
      if (dv > 0 && du < 0.25f * dv && (best_v == 0 || dv < best_v)) best_v = dv;
    }
    if (best_u > 0) along_u.push_back(best_u);
    if (best_v > 0) along_v.push_back(best_v);
  }
  const std::size_t samples = (n + stride - 1) / stride;
  if (along_u.empty() || along_v.empty() || along_u.size() < samples / 4 ||
      along_v.size() < samples / 4)
    return std::nullopt;
  const double pitch[2] = {median_of(along_u), median_of(along_v)};
  if (!(pitch[0] > 0) || !(pitch[1] > 0)) return std::nullopt;
  const Phase phase[2] = {lattice_phase(uv, 0, pitch[0]), lattice_phase(uv, 1, pitch[1])};
  if (phase[0].coherence < options.min_coherence || phase[1].coherence < options.min_coherence)
    return std::nullopt;

  // Lattice coordinates (the extent checked first: a lattice too large to build is no frame
  // this handles, and its coordinates need not fit a long); points off the lattice, or on a
  // node taken already, are irregular.
  std::vector<double> a(n), b(n);
  double a_lo = 0, a_hi = 0, b_lo = 0, b_hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = (double(uv[i].x()) - phase[0].offset) / pitch[0];
    b[i] = (double(uv[i].y()) - phase[1].offset) / pitch[1];
    a_lo = i == 0 ? a[i] : std::min(a_lo, a[i]);
    a_hi = i == 0 ? a[i] : std::max(a_hi, a[i]);
    b_lo = i == 0 ? b[i] : std::min(b_lo, b[i]);
    b_hi = i == 0 ? b[i] : std::max(b_hi, b[i]);
  }
  if (!((a_hi - a_lo + 2) * (b_hi - b_lo + 2) <= double(options.max_pixels))) return std::nullopt;
  const long c_lo = std::lround(a_lo), r_lo = std::lround(b_lo);
  const double w = std::round(a_hi) - double(c_lo) + 1, h = std::round(b_hi) - double(r_lo) + 1;
  if (!(w * h <= double(options.max_pixels)) || double(n) < options.min_fill * w * h)
    return std::nullopt;
  std::vector<long> col(n), row(n);
  std::size_t irregular = 0;
  for (std::size_t i = 0; i < n; ++i) {
    col[i] = std::lround(a[i]);
    row[i] = std::lround(b[i]);
    if (std::abs(a[i] - double(col[i])) > 0.25 || std::abs(b[i] - double(row[i])) > 0.25)
      ++irregular;
  }
  RangeImage image;
  image.width = int(w);
  image.height = int(h);
  image.pitch_u = float(pitch[0]);
  image.pitch_v = float(pitch[1]);
  image.u0 = float(phase[0].offset + double(c_lo) * pitch[0]);
  image.v0 = float(phase[1].offset + double(r_lo) * pitch[1]);
  image.pixels.assign(std::size_t(w * h), kNoPixelPoint);
  for (std::size_t i = 0; i < n; ++i) {
    Index& px = image.pixels[image.index(int(col[i] - c_lo), int(row[i] - r_lo))];
    if (px == kNoPixelPoint)
      px = Index(i);  // the first point in input order keeps a shared node
    else
      ++irregular;
  }
  if (double(irregular) > options.max_irregular * double(n)) return std::nullopt;
  return image;
}

std::vector<Index> frame_outline(const RangeImage& image) {
  const int w = image.width, h = image.height;
  const auto at = [&image](int x, int y) { return image.index(x, y); };
  // The empty pixels reachable from the image's edge: the outside of the frame.
  std::vector<char> outside(image.pixels.size(), 0);
  std::vector<std::pair<int, int>> stack;
  const auto visit = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h || outside[at(x, y)] ||
        image.pixels[at(x, y)] != kNoPixelPoint)
      return;
    outside[at(x, y)] = 1;
    stack.emplace_back(x, y);
  };
  for (int x = 0; x < w; ++x)
    visit(x, 0), visit(x, h - 1);
  for (int y = 0; y < h; ++y)
    visit(0, y), visit(w - 1, y);
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    visit(x - 1, y), visit(x + 1, y), visit(x, y - 1), visit(x, y + 1);
  }
  std::vector<Index> out;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const Index p = image.pixels[at(x, y)];
      if (p == kNoPixelPoint) continue;
      bool edge = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      for (int dy = -1; dy <= 1 && !edge; ++dy)
        for (int dx = -1; dx <= 1 && !edge; ++dx)
          edge = outside[at(x + dx, y + dy)];
      if (edge) out.push_back(p);
    }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<ImageGap> find_image_gaps(const RangeImage& image, std::span<const Vec3f> pts,
                                      float jump_length) {
  const int w = image.width, h = image.height;
  const auto at = [&image](int x, int y) { return image.index(x, y); };
  const auto empty = [&](int x, int y) { return image.pixels[at(x, y)] == kNoPixelPoint; };
  // Morphological opening by a 2 × 2 square: the empty pixels inside some empty 2 × 2 block.
  // What it removes is one pixel wide, which the pixels on either side span.
  std::vector<char> wide(image.pixels.size(), 0);
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x)
      if (empty(x, y) && empty(x + 1, y) && empty(x, y + 1) && empty(x + 1, y + 1))
        wide[at(x, y)] = wide[at(x + 1, y)] = wide[at(x, y + 1)] = wide[at(x + 1, y + 1)] = 1;

  std::vector<int> label(image.pixels.size(), -1);
  std::vector<int> rim_stamp(image.pixels.size(), -1);
  std::vector<ImageGap> gaps;
  std::vector<std::pair<int, int>> stack, region;
  int next = 0;
  for (int y0 = 0; y0 < h; ++y0)
    for (int x0 = 0; x0 < w; ++x0) {
      if (!wide[at(x0, y0)] || label[at(x0, y0)] >= 0) continue;
      // One 4-connected component of wide empty pixels.
      const int id = next++;
      region.clear();
      stack.assign(1, {x0, y0});
      label[at(x0, y0)] = id;
      bool open = false;  // reaches the image's edge: outside the frame, not a gap in it
      while (!stack.empty()) {
        const auto [x, y] = stack.back();
        stack.pop_back();
        region.emplace_back(x, y);
        open = open || x == 0 || y == 0 || x == w - 1 || y == h - 1;
        const int nx[4] = {x - 1, x + 1, x, x}, ny[4] = {y, y, y - 1, y + 1};
        for (int k = 0; k < 4; ++k)
          if (nx[k] >= 0 && ny[k] >= 0 && nx[k] < w && ny[k] < h && wide[at(nx[k], ny[k])] &&
              label[at(nx[k], ny[k])] < 0) {
            label[at(nx[k], ny[k])] = id;
            stack.emplace_back(nx[k], ny[k]);
          }
      }
      if (open) continue;
      // Its rim: the valid pixels 8-adjacent to it, ordered by angle about its pixel centroid.
      double cx = 0, cy = 0;
      for (const auto& [x, y] : region)
        cx += x, cy += y;
      cx /= double(region.size());
      cy /= double(region.size());
      std::vector<std::pair<double, Index>> rim;
      for (const auto& [x, y] : region)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int qx = x + dx, qy = y + dy;  // in range: the region does not touch the edge
            const Index p = image.pixels[at(qx, qy)];
            if (p == kNoPixelPoint || rim_stamp[at(qx, qy)] == id) continue;
            rim_stamp[at(qx, qy)] = id;
            rim.emplace_back(std::atan2(double(qy) - cy, double(qx) - cx), p);
          }
      std::sort(rim.begin(), rim.end());
      ImageGap gap;
      gap.pixels = region.size();
      gap.center_col = float(cx);
      gap.center_row = float(cy);
      for (const auto& [angle, p] : rim)
        gap.rim.push_back(p);
      double total = 0, jumps = 0;
      for (std::size_t i = 0; i < gap.rim.size(); ++i) {
        const float d = (pts[gap.rim[i]] - pts[gap.rim[(i + 1) % gap.rim.size()]]).norm();
        total += d;
        if (d > jump_length) jumps += d;
      }
      gap.jump_share = total > 0 ? float(jumps / total) : 0.0f;
      gaps.push_back(std::move(gap));
    }
  return gaps;
}

void face_the_camera(std::span<const Vec3f> pts, std::span<Vec3f> normals) {
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (normals[i].dot(pts[i]) > 0) normals[i] = -normals[i];
}

}  // namespace scanmend
