#pragma once
// The undo/redo history of `scanmend serve`: the holes filled so far, each with the choice that
// filled it (paper §5.3, §6.1: the user may try another source or placement and go back).

#include <memory>
#include <vector>

#include "scanmend/core/point_cloud.h"
#include "scanmend/fill/fill_holes.h"
#include "scanmend/fill/hole_choice.h"

namespace scanmend {

/// One hole filled with one choice.
struct AppliedFill {
  HoleChoice choice;
  HoleFillReport report;
  PointCloud added;  ///< the new points of this hole (FillResult::added of that hole alone)
};

/// The applied fills, in apply order, at most one per hole. Entries are shared between the
/// states of the history, so undo and redo copy pointers, never points.
using FillState = std::vector<std::shared_ptr<const AppliedFill>>;

/// A linear undo/redo history of FillStates. apply() makes a new state, which becomes the
/// current one; undo() and redo() step back and forth; an apply after an undo drops the redo
/// states (the usual editor behaviour).
class FillHistory {
 public:
  /// The current state: the fills the plan holds now.
  const FillState& current() const { return current_; }

  /// Adds `fill` to the current state, replacing an earlier fill of the same hole (which is
  /// removed from its place: the state stays in apply order). Clears the redo states.
  void apply(std::shared_ptr<const AppliedFill> fill);

  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }
  /// Steps back (forward); false, and nothing changes, when there is nothing to undo (redo).
  bool undo();
  bool redo();

  /// The fill of `hole_id` in the current state, or nullptr.
  const AppliedFill* find(int hole_id) const;

 private:
  FillState current_;
  std::vector<FillState> undo_, redo_;
};

}  // namespace scanmend
