#include "scanmend/fill/exemplar_inpainting.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace scanmend {
namespace {

Vec3f srgb_to_lab(const Vec3f& rgb) {
  auto linear = [](float c) {
    c = std::clamp(c, 0.f, 1.f);
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
  };
  const float r = linear(rgb.x()), g = linear(rgb.y()), b = linear(rgb.z());
  // XYZ relative to the D65 white point.
  const float x = (0.4124f * r + 0.3576f * g + 0.1805f * b) / 0.95047f;
  const float y = 0.2126f * r + 0.7152f * g + 0.0722f * b;
  const float z = (0.0193f * r + 0.1192f * g + 0.9505f * b) / 1.08883f;
  auto f = [](float t) { return t > 0.008856f ? std::cbrt(t) : 7.787f * t + 16.f / 116.f; };
  const float fx = f(x), fy = f(y), fz = f(z);
  return {116.f * fy - 16.f, 500.f * (fx - fy), 200.f * (fy - fz)};
}

bool inside(const ColorGrid& g, int x, int y) {
  return x >= 0 && y >= 0 && x < g.width && y < g.height;
}

bool known(const ColorGrid& g, int x, int y) {
  return inside(g, x, y) && g.state[g.at(x, y)] == ColorGrid::Known;
}

/// Summed-area table of Known cells: (width + 1) × (height + 1).
std::vector<int> known_integral(const ColorGrid& g) {
  std::vector<int> s(std::size_t(g.width + 1) * (g.height + 1), 0);
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      s[std::size_t(y + 1) * (g.width + 1) + x + 1] =
          (g.state[g.at(x, y)] == ColorGrid::Known) + s[std::size_t(y) * (g.width + 1) + x + 1] +
          s[std::size_t(y + 1) * (g.width + 1) + x] - s[std::size_t(y) * (g.width + 1) + x];
  return s;
}

/// True when every cell of the square [x − r, x + r] × [y − r, y + r] is in the grid and Known.
bool known_square(const ColorGrid& g, const std::vector<int>& s, int x, int y, int r) {
  if (x - r < 0 || y - r < 0 || x + r >= g.width || y + r >= g.height) return false;
  const std::size_t w = g.width + 1;
  const int n = s[(y + r + 1) * w + x + r + 1] - s[(y - r) * w + x + r + 1] -
                s[(y + r + 1) * w + x - r] + s[(y - r) * w + x - r];
  return n == (2 * r + 1) * (2 * r + 1);
}

/// The strongest lightness gradient, turned 90° (the isophote), among the cells of the 3 × 3
/// block around (x, y) whose four neighbours are Known.
Eigen::Vector2f isophote(const ColorGrid& g, const std::vector<Vec3f>& lab, int x, int y) {
  Eigen::Vector2f best = Eigen::Vector2f::Zero();
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const int qx = x + dx, qy = y + dy;
      if (!known(g, qx, qy) || !known(g, qx - 1, qy) || !known(g, qx + 1, qy) ||
          !known(g, qx, qy - 1) || !known(g, qx, qy + 1))
        continue;
      const float gx = 0.5f * (lab[g.at(qx + 1, qy)].x() - lab[g.at(qx - 1, qy)].x());
      const float gy = 0.5f * (lab[g.at(qx, qy + 1)].x() - lab[g.at(qx, qy - 1)].x());
      if (gx * gx + gy * gy > best.squaredNorm()) best = {-gy, gx};
    }
  return best;
}

/// The fill front's normal at (x, y): the gradient of the Known indicator.
Eigen::Vector2f front_normal(const ColorGrid& g, int x, int y) {
  const auto k = [&](int qx, int qy) { return known(g, qx, qy) ? 1.f : 0.f; };
  Eigen::Vector2f n(0.5f * (k(x + 1, y) - k(x - 1, y)), 0.5f * (k(x, y + 1) - k(x, y - 1)));
  const float len = n.norm();
  return len > 0 ? Eigen::Vector2f(n / len) : n;
}

/// Per cell, its distance (in cells; the 3–4 chamfer approximation of the Euclidean) to the
/// nearest cell that is not Known or outside the grid.
std::vector<float> known_clearance(const ColorGrid& g) {
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<float> d(g.state.size());
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      d[g.at(x, y)] = g.state[g.at(x, y)] == ColorGrid::Known ? inf : 0.f;
  auto get = [&](int x, int y) { return inside(g, x, y) ? d[g.at(x, y)] : 0.f; };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      float& v = d[g.at(x, y)];
      v = std::min({v, get(x - 1, y) + 1.f, get(x, y - 1) + 1.f, get(x - 1, y - 1) + 1.3333f,
                    get(x + 1, y - 1) + 1.3333f});
    }
  for (int y = g.height - 1; y >= 0; --y)
    for (int x = g.width - 1; x >= 0; --x) {
      float& v = d[g.at(x, y)];
      v = std::min({v, get(x + 1, y) + 1.f, get(x, y + 1) + 1.f, get(x + 1, y + 1) + 1.3333f,
                    get(x - 1, y + 1) + 1.3333f});
    }
  return d;
}

struct Offset {
  int dx, dy;
};

}  // namespace

std::vector<int> grow_from(const ColorGrid& g, ColorGrid::State seed, unsigned through, int reach) {
  std::vector<int> source(g.state.size(), -1), depth(g.state.size(), -1);
  std::deque<int> queue;
  for (std::size_t i = 0; i < g.state.size(); ++i)
    if (g.state[i] == seed) {
      source[i] = int(i);
      depth[i] = 0;
      queue.push_back(int(i));
    }
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    if (depth[c] >= reach) continue;
    const int x = c % g.width, y = c / g.width;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!inside(g, x + dx, y + dy)) continue;
        const std::size_t q = g.at(x + dx, y + dy);
        if (depth[q] >= 0 || !(through & (1u << g.state[q]))) continue;
        depth[q] = depth[c] + 1;
        source[q] = source[c];
        queue.push_back(int(q));
      }
  }
  return source;
}

std::vector<int> rim_cells(const ColorGrid& g, int reach) {
  const std::vector<int> source =
      grow_from(g, ColorGrid::Target, (1u << ColorGrid::Known) | (1u << ColorGrid::Target), reach);
  std::vector<int> rim;
  for (std::size_t i = 0; i < source.size(); ++i)
    if (source[i] >= 0 && g.state[i] == ColorGrid::Known) rim.push_back(int(i));
  return rim;
}

double foreign_share(const ColorGrid& before, const ColorGrid& filled, int reach, float min_de) {
  constexpr std::size_t kMaxRimColours = 1024;
  // A colour a few rim cells show (a rim grazing a line's edge) does not make it the rim's.
  constexpr double kMinRimShare = 0.02;
  const std::vector<int> rim = rim_cells(before, reach);
  std::vector<Vec3f> palette;
  for (std::size_t i = 0; i < rim.size(); i += rim.size() / kMaxRimColours + 1)
    palette.push_back(srgb_to_lab(before.colors[rim[i]]));
  std::size_t filled_cells = 0, foreign = 0;
  const float limit = min_de * min_de;
  for (std::size_t i = 0; i < before.state.size(); ++i) {
    if (before.state[i] != ColorGrid::Target || filled.state[i] != ColorGrid::Known) continue;
    ++filled_cells;
    const Vec3f c = srgb_to_lab(filled.colors[i]);
    std::size_t near = 0;
    for (const Vec3f& p : palette)
      near += (p - c).squaredNorm() <= limit;
    foreign += double(near) < kMinRimShare * double(palette.size());
  }
  return filled_cells ? double(foreign) / double(filled_cells) : 0.0;
}

float delta_e76(const Vec3f& a, const Vec3f& b) {
  return (srgb_to_lab(a) - srgb_to_lab(b)).norm();
}

ExemplarResult inpaint_exemplar(ColorGrid& g, const ExemplarOptions& options) {
  ExemplarResult res;
  const int hw = std::max(1, options.half_width);
  const std::size_t n = g.state.size();
  std::vector<Vec3f> lab(n, Vec3f::Zero());
  std::vector<float> confidence(n, 0.f);
  std::size_t targets = 0;
  std::vector<int> todo;  // the Target cells not filled yet, in row order
  for (std::size_t i = 0; i < n; ++i) {
    if (g.state[i] == ColorGrid::Target) todo.push_back(int(i));
    if (g.state[i] == ColorGrid::Known) {
      lab[i] = srgb_to_lab(g.colors[i]);
      confidence[i] = 1.f;
    }
    targets += g.state[i] == ColorGrid::Target;
  }
  // Sources are the patches Known at the start; filled cells are never copied again, so a
  // copied mistake does not spread (Criminisi et al. copy from the source region only too).
  std::vector<int> sources;
  const std::vector<int> integral = known_integral(g);
  for (int y = hw; y + hw < g.height; ++y)
    for (int x = hw; x + hw < g.width; ++x)
      if (known_square(g, integral, x, y, hw)) sources.push_back(int(g.at(x, y)));
  res.sources = sources.size();
  std::vector<Offset> patch;
  for (int dy = -hw; dy <= hw; ++dy)
    for (int dx = -hw; dx <= hw; ++dx)
      patch.push_back({dx, dy});
  const float area = float(patch.size());

  // The target patch's Known cells: their offset from the patch centre in the row-major array,
  // and their colour, so that each source costs one load per cell.
  std::vector<int> known_offsets;
  std::vector<Vec3f> known_lab;
  while (targets > 0 && !sources.empty()) {
    // The front cell of highest priority C(p) · D(p); ties to the first in row order.
    float best_priority = -1;
    int bx = -1, by = -1;
    float best_confidence = 0;
    std::erase_if(todo, [&](int c) { return g.state[c] != ColorGrid::Target; });
    for (const int cell : todo) {
      const int x = cell % g.width, y = cell / g.width;
      if (!known(g, x - 1, y) && !known(g, x + 1, y) && !known(g, x, y - 1) && !known(g, x, y + 1))
        continue;
      float c = 0;
      for (const Offset& o : patch)
        if (inside(g, x + o.dx, y + o.dy)) c += confidence[g.at(x + o.dx, y + o.dy)];
      c /= area;
      // D(p) = |isophote · n| / 100 (CIELAB lightness spans 0–100), plus a floor so that a
      // front through flat colour still advances by confidence.
      const float d = std::abs(isophote(g, lab, x, y).dot(front_normal(g, x, y))) / 100.f + 1e-3f;
      if (c * d > best_priority) {
        best_priority = c * d;
        bx = x;
        by = y;
        best_confidence = c;
      }
    }
    if (bx < 0) break;  // the remaining Target cells touch no Known cell
    known_offsets.clear();
    known_lab.clear();
    for (const Offset& o : patch)
      if (known(g, bx + o.dx, by + o.dy)) {
        known_offsets.push_back(o.dy * g.width + o.dx);
        known_lab.push_back(lab[g.at(bx + o.dx, by + o.dy)]);
      }

    // The source patch of least squared CIELAB difference over the target's Known cells.
    float best_d = std::numeric_limits<float>::infinity();
    int best_s = -1;
#pragma omp parallel
    {
      float local_d = std::numeric_limits<float>::infinity();
      int local_s = -1;
#pragma omp for schedule(static) nowait
      for (std::size_t k = 0; k < sources.size(); ++k) {
        const Vec3f* centre = lab.data() + sources[k];
        float d = 0;
        for (std::size_t j = 0; j < known_offsets.size(); ++j) {
          d += (centre[known_offsets[j]] - known_lab[j]).squaredNorm();
          if (d > local_d) break;  // cannot win: a tie is kept and decided by index below
        }
        if (d < local_d || (d == local_d && int(k) < local_s)) {
          local_d = d;
          local_s = int(k);
        }
      }
#pragma omp critical
      if (local_s >= 0 && (local_d < best_d || (local_d == best_d && local_s < best_s))) {
        best_d = local_d;
        best_s = local_s;
      }
    }
    if (best_s < 0) break;  // no finite difference (non-finite colours)
    const int sx = sources[best_s] % g.width, sy = sources[best_s] / g.width;
    for (const Offset& o : patch) {
      const int tx = bx + o.dx, ty = by + o.dy;
      if (!inside(g, tx, ty) || g.state[g.at(tx, ty)] != ColorGrid::Target) continue;
      const std::size_t t = g.at(tx, ty), src = g.at(sx + o.dx, sy + o.dy);
      g.colors[t] = g.colors[src];
      lab[t] = lab[src];
      confidence[t] = best_confidence;
      g.state[t] = ColorGrid::Known;
      --targets;
      ++res.filled;
    }
    ++res.iterations;
  }
  res.remaining = targets;
  return res;
}

namespace {

/// Solves, over the cells of `region` connected (4-neighbours, through the region) to a Known
/// cell outside it, Σ_j (f_i − f_j) = Σ_j (s_i − s_j) over region neighbours j and
/// Σ_j (f_i − c_j) = 0 over Known neighbours j outside it (c_j their colours): the harmonic
/// fill when `guidance` is null (s = 0), else Pérez et al.'s seamless cloning of the field s
/// with no gradient across the rim. The solved cells become Known with colour f.
std::size_t solve_on_grid(ColorGrid& g, const std::vector<std::uint8_t>& region,
                          const std::vector<Vec3f>* guidance) {
  const std::size_t n = g.state.size();
  std::vector<int> index(n, -1);
  std::vector<int> cells;
  std::deque<int> queue;
  const int step[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  auto outside_known = [&](int x, int y) { return known(g, x, y) && !region[g.at(x, y)]; };
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (!region[g.at(x, y)]) continue;
      for (const auto& st : step)
        if (outside_known(x + st[0], y + st[1])) {
          index[g.at(x, y)] = int(cells.size());
          cells.push_back(int(g.at(x, y)));
          queue.push_back(int(g.at(x, y)));
          break;
        }
    }
  while (!queue.empty()) {
    const int c = queue.front();
    queue.pop_front();
    const int x = c % g.width, y = c / g.width;
    for (const auto& st : step) {
      const int qx = x + st[0], qy = y + st[1];
      if (!inside(g, qx, qy)) continue;
      const std::size_t q = g.at(qx, qy);
      if (region[q] && index[q] < 0) {
        index[q] = int(cells.size());
        cells.push_back(int(q));
        queue.push_back(int(q));
      }
    }
  }
  if (cells.empty()) return 0;
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::MatrixX3d rhs = Eigen::MatrixX3d::Zero(Eigen::Index(cells.size()), 3);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const int x = cells[i] % g.width, y = cells[i] / g.width;
    double degree = 0;
    for (const auto& st : step) {
      const int qx = x + st[0], qy = y + st[1];
      if (!inside(g, qx, qy)) continue;
      const std::size_t q = g.at(qx, qy);
      if (outside_known(qx, qy)) {
        rhs.row(Eigen::Index(i)) += g.colors[q].cast<double>().transpose();
        degree += 1;
      } else if (index[q] >= 0) {
        entries.emplace_back(int(i), index[q], -1.0);
        if (guidance)
          rhs.row(Eigen::Index(i)) +=
              ((*guidance)[cells[i]] - (*guidance)[q]).cast<double>().transpose();
        degree += 1;
      }
    }
    entries.emplace_back(int(i), int(i), degree);
  }
  Eigen::SparseMatrix<double> a(Eigen::Index(cells.size()), Eigen::Index(cells.size()));
  a.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(a);
  if (solver.info() != Eigen::Success) return 0;
  const Eigen::MatrixX3d x = solver.solve(rhs);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    g.colors[cells[i]] =
        x.row(Eigen::Index(i)).transpose().cast<float>().cwiseMax(0.f).cwiseMin(1.f);
    g.state[cells[i]] = ColorGrid::Known;
  }
  return cells.size();
}

}  // namespace

std::size_t inpaint_harmonic(ColorGrid& g) {
  std::vector<std::uint8_t> region(g.state.size(), 0);
  for (std::size_t i = 0; i < region.size(); ++i)
    region[i] = g.state[i] == ColorGrid::Target;
  return solve_on_grid(g, region, nullptr);
}

std::size_t blend_into_rim(const ColorGrid& before, ColorGrid& filled) {
  std::vector<std::uint8_t> region(before.state.size(), 0);
  for (std::size_t i = 0; i < region.size(); ++i)
    region[i] = before.state[i] == ColorGrid::Target && filled.state[i] == ColorGrid::Known;
  const std::vector<Vec3f> guidance = filled.colors;
  return solve_on_grid(filled, region, &guidance);
}

ColorMethodTrial compare_color_methods(const ColorGrid& grid, float radius_cells, int trials,
                                       const ExemplarOptions& options) {
  ColorMethodTrial out;
  const int r = std::max(1, int(std::ceil(radius_cells)));
  // A trial's disc and a rim of half a patch around it must be Known: the disc is then a hole
  // in the context like the real one, with the patches around it to match.
  const float clear = radius_cells + 0.5f * float(std::max(1, options.half_width));
  const std::vector<float> room = known_clearance(grid);
  std::vector<int> centres;
  for (std::size_t i = 0; i < room.size(); ++i)
    if (room[i] > clear) centres.push_back(int(i));
  if (centres.empty() || trials <= 0) return out;
  // Evenly spaced over the context's cells (row order). Choosing discs whose rim varies like
  // the hole's instead was tried and not kept (docs/fill.md, "Session 17").
  std::vector<int> picked;
  const std::size_t count = std::min<std::size_t>(std::size_t(trials), centres.size());
  for (std::size_t t = 0; t < count; ++t)
    picked.push_back(centres[(2 * t + 1) * centres.size() / (2 * count)]);
  double sum_h = 0, sum_s = 0;
  std::size_t cells = 0;
  for (int c : picked) {
    const int cx = c % grid.width, cy = c / grid.width;
    // The trial hides a disc; the real hole (Target) takes no part in it.
    ColorGrid trial = grid;
    std::vector<int> hidden;
    for (std::size_t i = 0; i < trial.state.size(); ++i)
      if (trial.state[i] == ColorGrid::Target) trial.state[i] = ColorGrid::Empty;
    for (int y = cy - r; y <= cy + r; ++y)
      for (int x = cx - r; x <= cx + r; ++x)
        if (float((x - cx) * (x - cx) + (y - cy) * (y - cy)) < radius_cells * radius_cells) {
          trial.state[trial.at(x, y)] = ColorGrid::Target;
          hidden.push_back(int(trial.at(x, y)));
        }
    ColorGrid harmonic = trial;
    inpaint_harmonic(harmonic);
    const ColorGrid hidden_grid = trial;
    const ExemplarResult ex = inpaint_exemplar(trial, options);
    if (ex.remaining > 0) continue;
    blend_into_rim(hidden_grid, trial);
    double th = 0, ts = 0;
    std::size_t tc = 0;
    for (int i : hidden) {
      if (harmonic.state[i] != ColorGrid::Known) continue;
      th += delta_e76(harmonic.colors[i], grid.colors[i]);
      ts += delta_e76(trial.colors[i], grid.colors[i]);
      ++tc;
    }
    sum_h += th;
    sum_s += ts;
    cells += tc;
    ++out.trials;
  }
  if (cells > 0) {
    out.harmonic_de = sum_h / double(cells);
    out.synthesized_de = sum_s / double(cells);
  } else {
    out.trials = 0;
  }
  return out;
}

}  // namespace scanmend
