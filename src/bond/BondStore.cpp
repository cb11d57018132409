#include "bond/BondStore.h"

#include <algorithm>

#include "contact/ContactStore.h"

namespace dembreak {

std::size_t BondStore::intact_count() const {
  return static_cast<std::size_t>(
      std::count_if(bonds.begin(), bonds.end(), [](const ParallelBond& b) { return b.state == BondState::intact; }));
}

std::vector<std::pair<std::uint64_t, std::uint32_t>> BondStore::intact_keys() const {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  keys.reserve(bonds.size());
  for (std::uint32_t k = 0; k < bonds.size(); ++k)
    if (bonds[k].state == BondState::intact) keys.emplace_back(pair_key(bonds[k].id_a, bonds[k].id_b), k);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::pair<std::size_t, std::size_t> BondStore::broken_counts() const {
  std::size_t t = 0, s = 0;
  for (const auto& e : breaks) (e.mode == BondState::broken_tension ? t : s) += 1;
  return {t, s};
}

}  // namespace dembreak
