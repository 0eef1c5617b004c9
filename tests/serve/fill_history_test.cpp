// The undo/redo history of applied fills (fill_history.h).
#include "scanmend/serve/fill_history.h"

#include <gtest/gtest.h>

namespace scanmend {
namespace {

std::shared_ptr<const AppliedFill> fill_of(int hole_id, std::size_t points) {
  auto f = std::make_shared<AppliedFill>();
  f->choice.hole_id = hole_id;
  f->added.positions.assign(points, Vec3f::Zero());
  return f;
}

std::vector<int> ids(const FillHistory& h) {
  std::vector<int> out;
  for (const auto& f : h.current())
    out.push_back(f->choice.hole_id);
  return out;
}

TEST(FillHistory, EmptyHasNothingToUndoOrRedo) {
  FillHistory h;
  EXPECT_FALSE(h.can_undo());
  EXPECT_FALSE(h.can_redo());
  EXPECT_FALSE(h.undo());
  EXPECT_FALSE(h.redo());
  EXPECT_TRUE(h.current().empty());
  EXPECT_EQ(h.find(0), nullptr);
}

TEST(FillHistory, UndoRedoStepThroughTheStates) {
  FillHistory h;
  h.apply(fill_of(3, 10));
  h.apply(fill_of(1, 20));
  EXPECT_EQ(ids(h), (std::vector<int>{3, 1}));
  ASSERT_TRUE(h.undo());
  EXPECT_EQ(ids(h), (std::vector<int>{3}));
  EXPECT_TRUE(h.can_redo());
  ASSERT_TRUE(h.undo());
  EXPECT_TRUE(h.current().empty());
  EXPECT_FALSE(h.undo());
  ASSERT_TRUE(h.redo());
  ASSERT_TRUE(h.redo());
  EXPECT_EQ(ids(h), (std::vector<int>{3, 1}));
  EXPECT_FALSE(h.redo());
  EXPECT_EQ(h.find(1)->added.size(), 20u);
}

TEST(FillHistory, ReapplyReplacesTheHoleAndApplyClearsRedo) {
  FillHistory h;
  h.apply(fill_of(0, 5));
  h.apply(fill_of(2, 6));
  h.apply(fill_of(0, 7));  // replaces hole 0, which moves to the end
  EXPECT_EQ(ids(h), (std::vector<int>{2, 0}));
  EXPECT_EQ(h.find(0)->added.size(), 7u);
  ASSERT_TRUE(h.undo());  // the earlier fill of hole 0 comes back
  EXPECT_EQ(ids(h), (std::vector<int>{0, 2}));
  EXPECT_EQ(h.find(0)->added.size(), 5u);
  h.apply(fill_of(4, 1));
  EXPECT_FALSE(h.can_redo());
  EXPECT_EQ(ids(h), (std::vector<int>{0, 2, 4}));
}

}  // namespace
}  // namespace scanmend
