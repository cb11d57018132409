#include "contact/ContactStore.h"

#include <algorithm>

namespace dembreak {

void ContactStore::stash_history(std::span<const std::uint64_t> id) {
  stash_.clear();
  for (std::size_t c = 0; c < a.size(); ++c) {
    if (state[c] & bits(ContactState::touching))
      stash_.emplace_back(pair_key(id[a[c]], id[b[c]]), History{shear_force[c], state[c]});
  }
  std::sort(stash_.begin(), stash_.end(), [](const auto& l, const auto& r) { return l.first < r.first; });
}

void ContactStore::install_pairs(std::vector<std::pair<std::uint32_t, std::uint32_t>>&& pairs,
                                 std::span<const std::uint64_t> id, std::size_t particle_count) {
  const std::size_t n = pairs.size();
  a.resize(n);
  b.resize(n);
  shear_force.assign(n, Vec3{});
  state.assign(n, 0);
  bond.assign(n, -1);
  force_on_b.assign(n, Vec3{});
  cross_slot.assign(n, 0);
  owner_offset.assign(particle_count + 1, 0);
  for (std::size_t c = 0; c < n; ++c) ++owner_offset[std::min(pairs[c].first, pairs[c].second) + 1];
  for (std::size_t p = 0; p < particle_count; ++p) owner_offset[p + 1] += owner_offset[p];

#pragma omp parallel for schedule(static)
  for (std::size_t c = 0; c < n; ++c) {
    auto [i, j] = pairs[c];
    if (id[j] < id[i]) std::swap(i, j);
    a[c] = i;
    b[c] = j;
    if (stash_.empty()) continue;
    const std::uint64_t key = pair_key(id[i], id[j]);
    auto it =
        std::lower_bound(stash_.begin(), stash_.end(), key, [](const auto& e, std::uint64_t k) { return e.first < k; });
    if (it != stash_.end() && it->first == key) {
      shear_force[c] = it->second.shear_force;
      state[c] = it->second.state;
    }
  }
  stash_.clear();

  // Cross-block entries of the non-owner ball, in increasing contact index.
  incidence_offset.assign(particle_count + 1, 0);
  for (std::size_t c = 0; c < n; ++c)
    if (crosses_blocks(a[c], b[c])) ++incidence_offset[std::max(a[c], b[c]) + 1];
  for (std::size_t p = 0; p < particle_count; ++p) incidence_offset[p + 1] += incidence_offset[p];
  cross_force.assign(incidence_offset[particle_count], Vec3{});
  cross_torque.assign(incidence_offset[particle_count], Vec3{});
  std::vector<std::uint32_t> fill(incidence_offset.begin(), incidence_offset.end() - 1);
  for (std::size_t c = 0; c < n; ++c) {
    if (!crosses_blocks(a[c], b[c])) continue;
    cross_slot[c] = fill[std::max(a[c], b[c])]++;
  }
}

bool ContactStore::layout_consistent(std::size_t particle_count) const {
  const std::size_t n = a.size();
  if (b.size() != n || cross_slot.size() != n) return false;
  if (n == 0 && owner_offset.empty() && incidence_offset.empty()) return cross_force.empty() && cross_torque.empty();
  if (owner_offset.size() != particle_count + 1 || incidence_offset.size() != particle_count + 1) return false;
  if (owner_offset.front() != 0 || owner_offset.back() != n || incidence_offset.front() != 0) return false;
  for (std::size_t p = 0; p < particle_count; ++p) {
    if (owner_offset[p + 1] < owner_offset[p] || incidence_offset[p + 1] < incidence_offset[p]) return false;
    for (std::size_t c = owner_offset[p]; c < owner_offset[p + 1]; ++c)
      if (a[c] >= particle_count || b[c] >= particle_count || std::min(a[c], b[c]) != p) return false;
  }
  const std::size_t entries = incidence_offset.back();
  if (cross_force.size() != entries || cross_torque.size() != entries) return false;
  std::vector<std::uint32_t> fill(incidence_offset.begin(), incidence_offset.end() - 1);
  for (std::size_t c = 0; c < n; ++c) {
    if (!crosses_blocks(a[c], b[c])) continue;
    const std::uint32_t other = std::max(a[c], b[c]);
    if (fill[other] >= incidence_offset[other + 1] || cross_slot[c] != fill[other]++) return false;
  }
  for (std::size_t p = 0; p < particle_count; ++p)
    if (fill[p] != incidence_offset[p + 1]) return false;
  return true;
}

std::size_t ContactStore::touching_count() const {
  std::size_t n = 0;
  for (const std::uint8_t s : state) n += (s & bits(ContactState::touching)) ? 1 : 0;
  return n;
}

}  // namespace dembreak
