#pragma once
#include <memory>

#include "app/Scenario.h"

namespace dembreak {

struct MaterialDefaults {
  double density = 2650.0;
  double friction = 0.0;
};

/// Builds a stage from its table; `sim` carries the global settings (domain, material, walls).
std::unique_ptr<Stage> make_stage(Config& cfg, const Simulation& sim, const MaterialDefaults& material,
                                  std::size_t index);

/// Cycles `steps` (or until R_unb < until_ratio), recording history and progress.
/// Returns the cycles run.
std::uint64_t run_cycles(StageContext& ctx, std::uint64_t steps, double until_ratio);

}  // namespace dembreak
