#pragma once
// Loops shorter than this run on one thread: forking a team costs more than the work, and on a
// loaded machine spinning OpenMP workers can slow a small model by orders of magnitude.
#include <cstddef>

namespace dembreak {
inline constexpr std::size_t parallel_min_items = 4096;
}
