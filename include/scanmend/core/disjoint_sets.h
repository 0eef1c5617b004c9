#pragma once
// Union-find over 0..n-1 with path halving. The smaller index always stays the root, so the
// partition's representatives (and everything ordered by them) do not depend on the order in
// which pairs are united: boundary curves, front merging, curve selection and the fill's
// remainder groups all rely on that for thread-count-independent output.

#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

#include "scanmend/core/types.h"

namespace scanmend {

struct DisjointSets {
  std::vector<Index> parent;

  explicit DisjointSets(std::size_t n) : parent(n) {
    std::iota(parent.begin(), parent.end(), Index(0));
  }

  Index find(Index i) {
    while (parent[i] != i)
      i = parent[i] = parent[parent[i]];
    return i;
  }

  /// Joins the sets of a and b; false when they were already one.
  bool unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a == b) return false;
    if (a < b) std::swap(a, b);
    parent[a] = b;
    return true;
  }
};

}  // namespace scanmend
