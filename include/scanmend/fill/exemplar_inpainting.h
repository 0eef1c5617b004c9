#pragma once
// Colour synthesis on a hole's plane, beyond the paper: where no colour candidate matches its
// rim (FillOptions::min_color_similarity), the paper's fallback is a harmonic (smooth) colour,
// which smears a line or an edge that crosses the hole. Exemplar-based inpainting (Criminisi,
// Pérez and Toyama, "Region filling and object removal by exemplar-based image inpainting",
// IEEE TIP 2004) continues such structure from the hole's own context, cell by cell along the
// isophotes; a held-out test on the context decides, per hole, which of the two predicts its
// colours better (docs/fill.md, "Session 17: colour that continues").

#include <cstdint>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

/// A colour image over a plane: `width` × `height` cells, row-major from cell (0, 0).
struct ColorGrid {
  enum State : std::uint8_t { Empty = 0, Known = 1, Target = 2 };
  int width = 0, height = 0;
  std::vector<Vec3f> colors;        ///< width × height RGB in [0, 1] (meaningful where Known)
  std::vector<std::uint8_t> state;  ///< width × height State
  ColorGrid() = default;
  ColorGrid(int w, int h)
      : width(w),
        height(h),
        colors(std::size_t(w) * h, Vec3f::Zero()),
        state(std::size_t(w) * h, Empty) {}
  std::size_t at(int x, int y) const { return std::size_t(y) * width + x; }
};

struct ExemplarOptions {
  /// Patches are (2 half_width + 1)² cells: wider than a line crossing the hole (the room
  /// fragment's tape lines, 6–8 cells wide, break at 4 and continue at 6; docs/fill.md).
  int half_width = 6;
};

struct ExemplarResult {
  std::size_t filled = 0;     ///< Target cells given a colour
  std::size_t remaining = 0;  ///< Target cells left (no source patch, or off the front)
  int iterations = 0;         ///< patches copied
  std::size_t sources = 0;    ///< candidate source patches (fully Known)
};

/// Fills the Target cells of `grid` from its fully Known patches, highest priority first
/// (confidence × isophote strength across the fill front), each from the Known patch of least
/// squared CIELAB difference over the target patch's known cells; filled cells become Known.
/// Deterministic whatever the thread count (ties go to the lower source index).
ExemplarResult inpaint_exemplar(ColorGrid& grid, const ExemplarOptions& options = {});

/// Fills the Target cells of `grid` with the harmonic interpolation (4-neighbour Laplace
/// equation) of their Known neighbours; Target cells with no Known cell in reach stay Target.
/// Returns the cells filled.
std::size_t inpaint_harmonic(ColorGrid& grid);

/// Breadth-first growth over 8-neighbours (chessboard steps) from every cell in state `seed`
/// through cells whose state has its bit (1 << state) set in `through`, at most `reach` steps:
/// per cell, the seed it was first reached from (itself for a seed; row order breaks ties),
/// −1 where not reached.
std::vector<int> grow_from(const ColorGrid& grid, ColorGrid::State seed, unsigned through,
                           int reach);

/// The Known cells within `reach` cells (chessboard, through non-Empty cells) of a Target cell:
/// the hole's rim on the grid, in index order.
std::vector<int> rim_cells(const ColorGrid& grid, int reach);

/// The share of the Target cells of `before` that `filled` gave a colour that fewer than 2 % of
/// the rim's colours (rim_cells(before, reach), at most 1024 of them) lie within `min_de` (ΔE76)
/// of: colour the synthesis brought into the hole from beyond its rim — a piece of a tape line
/// pasted into a plain wall's hole, as Criminisi et al.'s match on a patch's known part allows.
double foreign_share(const ColorGrid& before, const ColorGrid& filled, int reach, float min_de);

/// Blends an exemplar fill into its rim (the paper's colour correction, §6.3, on the grid):
/// the cells that were Target in `before` and are Known in `filled` are solved for colours
/// with the filled colours' differences between neighbours and no step to the Known cells
/// around them (Pérez, Gangnet and Blake's seamless cloning). Returns the cells solved.
std::size_t blend_into_rim(const ColorGrid& before, ColorGrid& filled);

/// CIE 1976 ΔE between two sRGB colours in [0, 1] (D65).
float delta_e76(const Vec3f& a, const Vec3f& b);

struct ColorMethodTrial {
  int trials = 0;             ///< held-out discs tested (0: the context holds none)
  double harmonic_de = 0;     ///< mean ΔE76 of the harmonic fill over the held-out cells
  double synthesized_de = 0;  ///< the same for the exemplar fill
};

/// Hides up to `trials` discs of `radius_cells` of Known cells (centred on cells evenly spaced,
/// in row order, among those whose disc and half a patch around it are Known; the Target cells
/// take no part), fills each by both methods (the exemplar fill blended into its rim) and
/// compares them with the hidden colours: the hole's context judges which predicts it.
ColorMethodTrial compare_color_methods(const ColorGrid& grid, float radius_cells, int trials,
                                       const ExemplarOptions& options = {});

}  // namespace scanmend
