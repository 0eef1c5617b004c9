#include "scanmend/serve/fill_history.h"

#include <algorithm>

#include "scanmend/core/error.h"

namespace scanmend {

void FillHistory::apply(std::shared_ptr<const AppliedFill> fill) {
  SCANMEND_CHECK(fill != nullptr, "FillHistory::apply: no fill");
  undo_.push_back(current_);
  redo_.clear();
  const int id = fill->choice.hole_id;
  std::erase_if(current_, [&](const auto& f) { return f->choice.hole_id == id; });
  current_.push_back(std::move(fill));
}

bool FillHistory::undo() {
  if (undo_.empty()) return false;
  redo_.push_back(std::move(current_));
  current_ = std::move(undo_.back());
  undo_.pop_back();
  return true;
}

bool FillHistory::redo() {
  if (redo_.empty()) return false;
  undo_.push_back(std::move(current_));
  current_ = std::move(redo_.back());
  redo_.pop_back();
  return true;
}

const AppliedFill* FillHistory::find(int hole_id) const {
  for (const auto& f : current_)
    if (f->choice.hole_id == hole_id) return f.get();
  return nullptr;
}

}  // namespace scanmend
