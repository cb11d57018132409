#pragma once
// Cell-list search for candidate pairs: every pair with |d| < R_i + R_j + skin. The cell edge is
// at least 2 R_max + skin, so the 27-cell stencil is complete for any radius ratio.
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/Domain.h"
#include "core/Vec3.h"

namespace dembreak {

using SlotPair = std::pair<std::uint32_t, std::uint32_t>;

/// Returns candidate pairs (i < j by slot), ordered by i then by stencil scan: the order depends
/// only on the positions, not on the thread count.
std::vector<SlotPair> find_candidate_pairs(std::span<const Vec3> position, std::span<const double> radius,
                                           const Domain& domain, double skin);

/// Reference O(N²) search, for tests.
std::vector<SlotPair> brute_force_pairs(std::span<const Vec3> position, std::span<const double> radius,
                                        const Domain& domain, double skin);

/// Slot order that sorts particles along a Morton (Z-order) curve of a grid of cell `cell`.
std::vector<std::uint32_t> morton_order(std::span<const Vec3> position, double cell);

}  // namespace dembreak
