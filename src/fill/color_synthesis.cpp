// A hole's colour by exemplar inpainting on its plane, where it is not copied (docs/fill.md,
// "Session 17: colour that continues"; exemplar_inpainting.h).

#include <algorithm>
#include <chrono>
#include <cmath>

#include "fill_internal.h"
#include "scanmend/fill/exemplar_inpainting.h"

namespace scanmend::fill_detail {
namespace {

// The context is the input within this many hole radii of the hole's centre: room for source
// patches around the hole and for held-out discs beside it.
constexpr float kContextRadii = 3.0f;
// Points farther than this (× hole radius) from the hole's plane are another sheet, not context.
constexpr float kSheetRadii = 0.5f;
// A grid side of at most this many cells bounds the search (a large hole gets coarser cells).
constexpr int kMaxGridCells = 400;
// Held-out discs: as many, of this fraction of the hole's radius (at most kMaxTrialCells).
constexpr int kTrials = 8;
constexpr float kTrialRadii = 0.6f;
constexpr float kMaxTrialCells = 16.f;
// The synthesis is refused when more than kMaxForeignShare of its cells have a colour that fewer
// than 2 % of the rim's cells show within kForeignDeltaE: a piece of a tape line pasted into a
// plain wall's hole (room_rescan_donor holes 0 and 3: 3.6 % and 9.6 %, against at most 2.1 % on
// the 12 other holes the held-out test chose; docs/fill.md, "Session 17").
constexpr float kForeignDeltaE = 15.f;
constexpr double kMaxForeignShare = 0.03;

struct CellIndex {
  int x = -1, y = -1;
};

/// Empty cells within `reach` cells (chessboard) of a Known cell take the colour of the nearest
/// one, found breadth first: the grid is finer than the scan's rows (area_spacing), and the
/// patches match at the rim's sample spacing, where a tape line is 6–8 cells wide.
void close_sampling_gaps(ColorGrid& g, int reach) {
  const std::vector<int> source = grow_from(g, ColorGrid::Known, 1u << ColorGrid::Empty, reach);
  for (std::size_t i = 0; i < source.size(); ++i)
    if (source[i] >= 0 && g.state[i] == ColorGrid::Empty) {
      g.colors[i] = g.colors[source[i]];
      g.state[i] = ColorGrid::Known;
    }
}

/// Marks the new points' cells and their 8 neighbours Target, then the Empty cells mostly
/// surrounded by Target (≥ 40 % of the 5 × 5 block), so the hole is one region without pinholes.
void mark_targets(ColorGrid& g, const std::vector<CellIndex>& cells) {
  std::vector<std::uint8_t> mark(g.state.size(), 0);
  for (const CellIndex& c : cells) {
    if (c.x < 0) continue;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int qx = c.x + dx, qy = c.y + dy;
        if (qx >= 0 && qy >= 0 && qx < g.width && qy < g.height) mark[g.at(qx, qy)] = 1;
      }
  }
  std::vector<std::uint8_t> closed = mark;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x) {
      if (mark[g.at(x, y)]) continue;
      int n = 0;
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int qx = x + dx, qy = y + dy;
          n += qx >= 0 && qy >= 0 && qx < g.width && qy < g.height && mark[g.at(qx, qy)];
        }
      if (n >= 10) closed[g.at(x, y)] = 1;
    }
  // A cell the new points share with input points is synthesized too: its new points then
  // continue the context's pattern rather than average it.
  for (std::size_t i = 0; i < closed.size(); ++i)
    if (closed[i]) g.state[i] = ColorGrid::Target;
}

/// The side of the square each context point stands for: sqrt(π ρ₈² / 8) with ρ₈ the median
/// distance to the 8th neighbour over up to 256 context points. A scan's rows may lie farther
/// apart than its points along them (the room fragment: nearest neighbour 0.0036, rows about
/// twice that), and a cell of the nearest-neighbour spacing would leave most cells empty.
float area_spacing(const FillPreparation::Impl& s, const std::vector<Index>& context) {
  constexpr std::size_t kNeighbours = 9;  // the point itself and 8 others
  std::vector<float> rho;
  std::vector<Neighbor> nn;
  const std::size_t stride = subsample_stride(context.size(), 256);
  for (std::size_t i = 0; i < context.size(); i += stride)
    if (s.tree->knn(s.cloud.positions[context[i]], kNeighbours, nn) == kNeighbours)
      rho.push_back(std::sqrt(nn.back().sq_distance));
  if (rho.empty()) return 0;
  const float r8 = median(rho);
  return std::sqrt(3.14159265f * r8 * r8 / 8.f);
}

}  // namespace

void synthesize_hole_colors(const FillPreparation::Impl& s, const HoleSetup& h,
                            const FillOptions& options, HoleOutput& out) {
  if (!(options.color_synthesis_margin > 0) || !s.cloud.has_colors() || out.positions.empty() ||
      out.colors.size() != out.positions.size())
    return;
  const auto t0 = std::chrono::steady_clock::now();
  ColorSynthesisReport& rep = out.report.color_synthesis;
  const float r = std::max(h.radius, h.sample_spacing);
  const LocalFrame& frame = h.frame;
  std::vector<Neighbor> near;
  s.tree->radius(frame.origin, kContextRadii * r, near);
  std::vector<Eigen::Vector2f> context;  // the context points on the hole's sheet, in the plane
  std::vector<Index> context_index;
  for (const Neighbor& q : near) {
    const Vec3f l = frame.to_local(s.cloud.positions[q.index]);
    if (std::abs(l.z()) >= kSheetRadii * r) continue;
    context.emplace_back(l.x(), l.y());
    context_index.push_back(q.index);
  }
  if (context.empty()) return;
  std::vector<Vec3f> fresh(out.positions.size());
  for (std::size_t i = 0; i < fresh.size(); ++i)
    fresh[i] = frame.to_local(out.positions[i]);

  float lo_x = std::numeric_limits<float>::infinity(), lo_y = lo_x, hi_x = -lo_x, hi_y = -lo_x;
  auto extend = [&](float x, float y) {
    lo_x = std::min(lo_x, x), lo_y = std::min(lo_y, y);
    hi_x = std::max(hi_x, x), hi_y = std::max(hi_y, y);
  };
  for (const Eigen::Vector2f& c : context)
    extend(c.x(), c.y());
  for (const Vec3f& f : fresh)
    if (std::abs(f.z()) < r) extend(f.x(), f.y());
  const ExemplarOptions ex;
  const int pad = ex.half_width + 2;
  const float cell = std::max(h.sample_spacing,
                              std::max(hi_x - lo_x, hi_y - lo_y) / float(kMaxGridCells - 2 * pad));
  if (!(cell > 0)) return;
  const int width = int((hi_x - lo_x) / cell) + 1 + 2 * pad;
  const int height = int((hi_y - lo_y) / cell) + 1 + 2 * pad;
  auto cell_of = [&](float x, float y) {
    return CellIndex{std::clamp(int((x - lo_x) / cell) + pad, 0, width - 1),
                     std::clamp(int((y - lo_y) / cell) + pad, 0, height - 1)};
  };
  ColorGrid grid(width, height);
  std::vector<int> count(grid.state.size(), 0);
  for (std::size_t i = 0; i < context.size(); ++i) {
    const CellIndex k = cell_of(context[i].x(), context[i].y());
    grid.colors[grid.at(k.x, k.y)] += s.cloud.colors[context_index[i]];
    ++count[grid.at(k.x, k.y)];
  }
  for (std::size_t i = 0; i < count.size(); ++i)
    if (count[i] > 0) {
      grid.colors[i] /= float(count[i]);
      grid.state[i] = ColorGrid::Known;
    }
  std::vector<CellIndex> fresh_cells(fresh.size());
  for (std::size_t i = 0; i < fresh.size(); ++i)
    if (std::abs(fresh[i].z()) < r) fresh_cells[i] = cell_of(fresh[i].x(), fresh[i].y());
  mark_targets(grid, fresh_cells);
  close_sampling_gaps(grid, std::max(1, int(std::ceil(area_spacing(s, context_index) / cell))));

  rep.tried = true;
  rep.grid_width = width;
  rep.grid_height = height;
  rep.cell = cell;
  const ColorMethodTrial trial =
      compare_color_methods(grid, std::min(kTrialRadii * r / cell, kMaxTrialCells), kTrials, ex);
  rep.trials = trial.trials;
  rep.harmonic_de = trial.harmonic_de;
  rep.synthesized_de = trial.synthesized_de;
  rep.chosen =
      trial.trials > 0 && trial.synthesized_de < options.color_synthesis_margin * trial.harmonic_de;
  ColorGrid filled;
  if (rep.chosen) {
    filled = grid;
    inpaint_exemplar(filled, ex);
    blend_into_rim(grid, filled);
    rep.foreign_share = foreign_share(grid, filled, ex.half_width, kForeignDeltaE);
    rep.chosen = rep.foreign_share <= kMaxForeignShare;
  }
  if (rep.chosen) {
    for (std::size_t i = 0; i < fresh_cells.size(); ++i) {
      const CellIndex& k = fresh_cells[i];
      if (k.x < 0) continue;
      const std::size_t c = grid.at(k.x, k.y);
      if (grid.state[c] != ColorGrid::Target || filled.state[c] != ColorGrid::Known) continue;
      out.colors[i] = filled.colors[c];
      ++rep.points;
    }
  }
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace scanmend::fill_detail
