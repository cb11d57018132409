// What the stages share (stage/StageSupport.h): cycling, cycling to equilibrium, the plotting scripts.
#include "stage/StageSupport.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/Error.h"
#include "io/Config.h"
#include "io/ParameterReader.h"
#include "io/RunFiles.h"
#include "measure/InertialNumber.h"
#include "stage/HistoryWriter.h"
#include "stage/Interrupt.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"

namespace dembreak {

namespace {

/// Stops the run (exit 3) when the state has become non-finite: a time step, stiffness, density
/// or load the arithmetic cannot hold makes positions, velocities or forces inf or NaN, and every
/// later output would be garbage.
void check_finite(const StageContext& ctx) {
  const Simulation& sim = ctx.sim;
  const ParticleStore& p = sim.particles;
  const auto finite = [](const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  for (std::size_t i = 0; i < p.size(); ++i) {
    const char* what = !finite(p.position[i])           ? "position"
                       : !finite(p.velocity[i])         ? "velocity"
                       : !finite(p.angular_velocity[i]) ? "angular velocity"
                       : !finite(p.force[i])            ? "force"
                                                        : nullptr;
    if (what)
      throw SimulationError(fmt::format(
          "stage '{}': step {}: ball {} has a non-finite {}: the state diverged. Check the time step, the "
          "stiffnesses, densities and radii, and the loads (gravity, servo targets)",
          ctx.stage_name, sim.step, p.id[i], what));
  }
  for (std::size_t w = 0; w < sim.walls.size(); ++w)
    if (!std::isfinite(sim.wall_stress(w)) || !std::isfinite(sim.walls[w].velocity))
      throw SimulationError(fmt::format("stage '{}': step {}: wall '{}' has a non-finite stress or velocity: the "
                                        "state diverged",
                                        ctx.stage_name, sim.step, sim.walls[w].name));
  if (!(sim.dt > 0.0 && std::isfinite(sim.dt)))
    throw SimulationError(fmt::format("stage '{}': step {}: the time step is {} s", ctx.stage_name, sim.step, sim.dt));
}

/// σ_req met by every active servo wall: |σ_w − σ_req| ≤ tol σ_req (docs/model.md §4.4). A zero
/// target is met within tol × 1e-3 of the largest target. `worst` names the farthest wall.
bool servo_targets_met(const Simulation& sim, double tolerance, std::string* worst) {
  double largest = 0.0;
  for (const auto& w : sim.walls)
    if (w.servo.active) largest = std::max(largest, w.servo.ramp_end);
  bool met = true;
  double worst_excess = -1.0;
  for (std::size_t k = 0; k < sim.walls.size(); ++k) {
    const Wall& w = sim.walls[k];
    if (!w.servo.active) continue;
    const double allowed = tolerance * std::max(w.servo.ramp_end, 1e-3 * largest);
    const double miss = std::abs(sim.wall_stress(k) - w.servo.ramp_end);
    const double excess = allowed > 0.0 ? miss / allowed : (miss > 0.0 ? 1e300 : 0.0);
    if (excess > 1.0 || !w.servo.ramp_finished()) met = false;
    if (worst && excess > worst_excess) {
      worst_excess = excess;
      *worst = fmt::format("wall '{}' at {:.6g} MPa against {:.6g} MPa", w.name, sim.wall_stress(k) / 1e6,
                           w.servo.ramp_end / 1e6);
    }
  }
  return met;
}

std::string wall_stress_list(const Simulation& sim) {
  std::string out;
  for (std::size_t k = 0; k < sim.walls.size(); ++k)
    out += fmt::format("{}{} {:.6g} MPa", out.empty() ? "" : ", ", sim.walls[k].name, sim.wall_stress(k) / 1e6);
  return out;
}

}  // namespace

std::uint64_t run_cycles(StageContext& ctx, std::uint64_t steps, double until_ratio) {
  const std::uint64_t history_interval = ctx.history_interval;
  Simulation& sim = ctx.sim;
  const std::uint64_t start = sim.step;
  double ratio = 0.0;
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.cycle_once();
    ++ctx.stage_cycles;
    const bool record = history_interval > 0 && sim.step % history_interval == 0;
    // R_unb is checked every 100 cycles of the stage (docs/model.md §5.5), counted across resumes.
    const bool check = until_ratio > 0.0 && ctx.stage_cycles % ratio_check_interval == 0;
    if (ctx.stage_cycles % ratio_check_interval == 0) {
      check_finite(ctx);
      ctx.max_inertial_number = std::max(ctx.max_inertial_number, inertial_number(sim));
    }
    if (record || check || ctx.progress.enabled()) {
      if (record || check) ratio = ctx.unbalanced_ratio ? ctx.unbalanced_ratio(sim) : sim.unbalanced_force_ratio();
      if (record) ctx.history.record(sim, ctx.stage_name, ratio);
      ctx.progress.update(ctx.stage_cycles, sim.time, ratio);
    }
    // Before the checkpoint of the same step: a run resumed from it finds the frame written.
    if (ctx.vtk_interval > 0 && sim.step % ctx.vtk_interval == 0 && ctx.write_vtk_frame) ctx.write_vtk_frame(sim);
    if (check && ratio < until_ratio) break;
    if (const int sig = interrupt_requested()) {
      const std::filesystem::path file = ctx.out_dir / run_files::interrupted_checkpoint;
      ctx.save_checkpoint(file, nullptr);
      throw RunInterrupted{sig, file};
    }
    if (ctx.checkpoint_interval > 0 && sim.step % ctx.checkpoint_interval == 0)
      ctx.save_checkpoint(ctx.out_dir / (ctx.keep_checkpoints ? run_files::numbered_checkpoint(sim.step, ctx.stage_name)
                                                              : std::string(run_files::periodic_checkpoint)),
                          nullptr);
  }
  if (steps > 0) check_finite(ctx);
  return sim.step - start;
}

std::uint64_t equilibrate(StageContext& ctx, const EquilibriumCriteria& eq, std::uint64_t origin) {
  Simulation& sim = ctx.sim;
  for (;;) {
    const std::uint64_t used = ctx.stage_cycles - origin;
    // Checks fall on multiples of 100 stage cycles, so a resumed stage checks at the same steps;
    // a stage resumed from a checkpoint written on such a step (before that step's check) checks
    // first.
    if (used > 0 && ctx.stage_cycles % ratio_check_interval == 0 && servo_targets_met(sim, eq.tolerance, nullptr) &&
        sim.unbalanced_force_ratio() < eq.until_ratio)
      return used;
    if (used >= eq.max_cycles) {
      std::string worst;
      const bool met = servo_targets_met(sim, eq.tolerance, &worst);
      const double ratio = sim.unbalanced_force_ratio();
      std::string cause;
      if (!met) cause = fmt::format("servo target not reached ({}, tolerance {})", worst, eq.tolerance);
      if (ratio >= eq.until_ratio)
        cause += fmt::format("{}R_unb = {:.3g} is above until_ratio = {}", cause.empty() ? "" : "; ", ratio,
                             eq.until_ratio);
      throw SimulationError(fmt::format(
          "stage '{}': no equilibrium within max_cycles = {} ({}); reached: {}. Raise max_cycles, relax tolerance or "
          "until_ratio, or check the targets",
          ctx.stage_name, eq.max_cycles, cause, wall_stress_list(sim)));
    }
    const std::uint64_t to_check = ratio_check_interval - ctx.stage_cycles % ratio_check_interval;
    run_cycles(ctx, std::min(to_check, eq.max_cycles - used), 0.0);
  }
}

std::optional<VerticalAxis> read_vertical_axis(Config& cfg) {
  if (!cfg.has("axis")) return std::nullopt;
  const Vec3 v = read_vector_parameter(cfg, vertical_axis_parameter, std::nullopt);
  return VerticalAxis{v.x, v.y};
}

EquilibriumCriteria read_equilibrium(Config& cfg, std::uint64_t default_max_cycles) {
  EquilibriumCriteria eq;
  ParameterReader read(cfg, equilibrium_parameters, eq);
  read("tolerance");
  read("until_ratio");
  read("max_cycles", static_cast<double>(default_max_cycles));
  return eq;
}

std::filesystem::path tools_dir() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "dembreak" / "tools";
    if (std::filesystem::exists(installed / "plot_breakout_section.py", ec)) return installed;
  }
  return DEMBREAK_TOOLS_DIR;
}

std::string plot_python() {
  const char* env = std::getenv("DEMBREAK_PYTHON");
  // Debian's interpreter is the one python3-matplotlib installs into.
  return env ? env : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
}

std::optional<double> axis_wall_stress(const Simulation& sim, int axis, bool servo_targets) {
  double sum = 0.0;
  int walls = 0;
  for (std::size_t w = 0; w < sim.walls.size(); ++w) {
    const Wall& wall = sim.walls[w];
    if (!wall.is_plane() || !(std::abs(wall.normal[axis]) > 1.0 - 1e-12)) continue;
    sum += servo_targets && wall.servo.active ? wall.servo.ramp_end : sim.wall_stress(w);
    ++walls;
  }
  if (walls == 0) return std::nullopt;
  return sum / walls;
}

}  // namespace dembreak
