#pragma once
// All parallel bonds of a model, intact or not, keyed by particle ids so they survive
// neighbour rebuilds and re-ordering; and the crack log (one event per failure, docs/model.md §2.5).
#include <cstdint>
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

class BondStore {
 public:
  std::vector<ParallelBond> bonds;
  std::vector<BondBreak> breaks;
  double moment_factor = 1.0;  ///< β of docs/model.md §2.4
  /// false: bonds that reach their strength keep carrying load (a control run without bond failure).
  bool failure_enabled = true;

  std::size_t intact_count() const;
  /// (pair key, bond index) of the intact bonds, sorted by key.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> intact_keys() const;
  /// Broken-bond counts {tension, shear}.
  std::pair<std::size_t, std::size_t> broken_counts() const;
};

}  // namespace dembreak
