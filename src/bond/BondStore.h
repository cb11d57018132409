#pragma once
// All parallel bonds of a model, intact or not, keyed by particle ids so they survive
// neighbour rebuilds and re-ordering; and the crack log (one event per failure, docs/model.md §2.5).
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "bond/ParallelBond.h"
#include "core/Vec3.h"

namespace dembreak {

struct BondBreak {
  std::uint64_t step = 0;
  double time = 0.0;
  std::uint32_t stage = 0;  ///< index into Simulation::stage_names
  BondState mode = BondState::broken_tension;
  Vec3 point{};  ///< contact point x_c at failure
  std::uint64_t id_a = 0, id_b = 0;
  double radius_multiplier = 0.0;
  double sigma_max = 0.0, tau_max = 0.0;
};

/// The step an output file gives a logged event (a bond failure here, a crushed grain in the
/// crushing log, which logs alike): the number of the cycle it happened in, as history.csv counts
/// steps (its row N is the state after N cycles, the first row that counts the event). The logs
/// keep the step count at the start of that cycle (docs/model.md §9), one less.
constexpr std::uint64_t reported_step(std::uint64_t logged_step) { return logged_step + 1; }

/// The bonds as columns, one per member of ParallelBond (structure of arrays), so that the force
/// loop updates them with unit-stride vector loads and stores (docs/performance.md, "Bonds as
/// columns"). `bond(k)` and `set(k, …)` give one bond as the value type the formulas of
/// bond/ParallelBond.h take.
class BondStore {
 public:
  // Properties (docs/model.md §2.2); see ParallelBond for each member's meaning.
  std::vector<std::uint64_t> id_a, id_b;
  std::vector<double> radius, radius_multiplier, kn, ks, tensile_strength, cohesion, tan_friction, stiffness_scale;
  // State (§2.3).
  std::vector<double> fn, mt;
  std::vector<Vec3> fs, mb, normal;
  std::vector<BondState> state;

  std::vector<BondBreak> breaks;
  double moment_factor = 1.0;  ///< β of docs/model.md §2.4
  /// false: bonds that reach their strength keep carrying load (a control run without bond failure).
  bool failure_enabled = true;

  std::size_t size() const { return id_a.size(); }
  bool empty() const { return id_a.empty(); }
  ParallelBond bond(std::size_t k) const;
  void set(std::size_t k, const ParallelBond& b);
  void push_back(const ParallelBond& b);
  /// Every bond as a value, in store order (the checkpoint's and the output files' order).
  std::vector<ParallelBond> records() const;
  void assign(const std::vector<ParallelBond>& records);
  /// Reorders the bonds: bond k becomes the former bond `order[k]`; `order` is a permutation.
  void permute(std::span<const std::uint32_t> order);

  std::size_t intact_count() const;
  /// (pair key, bond index) of the intact bonds, sorted by key.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> intact_keys() const;
  /// Broken-bond counts {tension, shear}.
  std::pair<std::size_t, std::size_t> broken_counts() const;

 private:
  template <class F>
  void for_each_column(F&& f) {
    f(id_a), f(id_b), f(radius), f(radius_multiplier), f(kn), f(ks), f(tensile_strength), f(cohesion),
        f(tan_friction), f(stiffness_scale), f(fn), f(mt), f(fs), f(mb), f(normal), f(state);
  }
};

}  // namespace dembreak
