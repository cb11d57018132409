#include "bond/BondStore.h"

#include <algorithm>

#include "contact/ContactStore.h"

namespace dembreak {

ParallelBond BondStore::bond(std::size_t k) const {
  ParallelBond b;
  b.id_a = id_a[k];
  b.id_b = id_b[k];
  b.radius = radius[k];
  b.radius_multiplier = radius_multiplier[k];
  b.kn = kn[k];
  b.ks = ks[k];
  b.tensile_strength = tensile_strength[k];
  b.cohesion = cohesion[k];
  b.tan_friction = tan_friction[k];
  b.stiffness_scale = stiffness_scale[k];
  b.fn = fn[k];
  b.fs = fs[k];
  b.mt = mt[k];
  b.mb = mb[k];
  b.normal = normal[k];
  b.state = state[k];
  return b;
}

void BondStore::set(std::size_t k, const ParallelBond& b) {
  id_a[k] = b.id_a;
  id_b[k] = b.id_b;
  radius[k] = b.radius;
  radius_multiplier[k] = b.radius_multiplier;
  kn[k] = b.kn;
  ks[k] = b.ks;
  tensile_strength[k] = b.tensile_strength;
  cohesion[k] = b.cohesion;
  tan_friction[k] = b.tan_friction;
  stiffness_scale[k] = b.stiffness_scale;
  fn[k] = b.fn;
  fs[k] = b.fs;
  mt[k] = b.mt;
  mb[k] = b.mb;
  normal[k] = b.normal;
  state[k] = b.state;
}

void BondStore::push_back(const ParallelBond& b) {
  const std::size_t k = size();
  for_each_column([k](auto& column) { column.resize(k + 1); });
  set(k, b);
}

std::vector<ParallelBond> BondStore::records() const {
  std::vector<ParallelBond> out(size());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = bond(k);
  return out;
}

void BondStore::assign(const std::vector<ParallelBond>& records) {
  for_each_column([n = records.size()](auto& column) { column.resize(n); });
  for (std::size_t k = 0; k < records.size(); ++k) set(k, records[k]);
}

void BondStore::permute(std::span<const std::uint32_t> order) {
  for_each_column([order](auto& column) {
    std::remove_reference_t<decltype(column)> out(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) out[k] = column[order[k]];
    column.swap(out);
  });
}

std::size_t BondStore::intact_count() const {
  return static_cast<std::size_t>(std::count(state.begin(), state.end(), BondState::intact));
}

std::vector<std::pair<std::uint64_t, std::uint32_t>> BondStore::intact_keys() const {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keys;
  keys.reserve(size());
  for (std::uint32_t k = 0; k < size(); ++k)
    if (state[k] == BondState::intact) keys.emplace_back(pair_key(id_a[k], id_b[k]), k);
  std::sort(keys.begin(), keys.end());
  return keys;
}

std::pair<std::size_t, std::size_t> BondStore::broken_counts() const {
  std::size_t t = 0, s = 0;
  for (const auto& e : breaks) (e.mode == BondState::broken_tension ? t : s) += 1;
  return {t, s};
}

}  // namespace dembreak
