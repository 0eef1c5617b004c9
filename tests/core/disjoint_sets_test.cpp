#include "scanmend/core/disjoint_sets.h"

#include <gtest/gtest.h>

namespace scanmend {
namespace {

TEST(DisjointSets, SmallestIndexIsTheRootWhateverTheUnionOrder) {
  DisjointSets forward(6), backward(6);
  const std::pair<Index, Index> pairs[] = {{4, 5}, {3, 4}, {1, 3}, {0, 2}};
  for (auto [a, b] : pairs)
    EXPECT_TRUE(forward.unite(a, b));
  for (int k = 3; k >= 0; --k)
    EXPECT_TRUE(backward.unite(pairs[k].second, pairs[k].first));
  for (Index i = 0; i < 6; ++i)
    EXPECT_EQ(forward.find(i), backward.find(i)) << i;
  EXPECT_EQ(forward.find(5), 1u);
  EXPECT_EQ(forward.find(2), 0u);
  EXPECT_FALSE(forward.unite(5, 1));
  EXPECT_NE(forward.find(0), forward.find(4));
}

}  // namespace
}  // namespace scanmend
