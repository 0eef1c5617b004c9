#pragma once
// Counter-based random draws: a value that depends on its key only (a hole and a point index,
// a lattice cell), so that results do not depend on the thread count or the order of work.

#include <cstdint>

namespace scanmend {

/// splitmix64's finalizer (Steele, Lea & Flood 2014): a well-mixed 64-bit hash of `x`.
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// A uniform draw in [0, 1) keyed by `x`.
constexpr double unit_hash(std::uint64_t x) {
  return double(splitmix64(x) >> 11) * 0x1.0p-53;
}

}  // namespace scanmend
