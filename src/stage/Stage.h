#pragma once
// The stage interface and what a running stage sees of its run (StageContext). No TOML here:
// stages are built from their tables by the factories of stage/StageRegistry.h, and run on the
// model through this interface alone, so a stage's run never reaches the scenario parser.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/StageState.h"

namespace dembreak {

class Progress;
class HistoryWriter;
class VtkCollections;

struct StageContext {
  Simulation& sim;
  Random& rng;
  HistoryWriter& history;
  Progress& progress;
  std::string stage_name;
  std::size_t stage_index = 0;
  std::size_t stage_count = 0;
  std::uint64_t history_interval = 100;
  std::filesystem::path out_dir;
  /// Cycles run by this stage so far, including those before a resume.
  std::uint64_t stage_cycles = 0;
  /// The stage's own progress record (stage/StageProgress.h) kept in checkpoints, so a resumed
  /// stage continues where it stopped; empty until the stage has begun.
  StageState stage_state{};
  /// Largest inertial number seen in this stage's cycling (docs/model.md §3.5), sampled every 100
  /// cycles, across resumes (kept in checkpoints).
  double max_inertial_number = 0.0;
  /// The R_unb that run_cycles checks and records; empty: the whole specimen's.
  std::function<double(const Simulation&)> unbalanced_ratio;
  bool resumed = false;
  /// Cycles between automatic checkpoints to out_dir/checkpoint.ckpt (0 = none).
  std::uint64_t checkpoint_interval = 0;
  /// Each periodic checkpoint in a file of its own, checkpoint-STEP-STAGE.ckpt, instead of
  /// overwriting checkpoint.ckpt.
  bool keep_checkpoints = false;
  /// Writes a checkpoint of the run to a path. With `finished_report`, the current stage is
  /// recorded as done (with that report) and a resume starts at the next stage.
  std::function<void(const std::filesystem::path&, const nlohmann::json* finished_report)> save_checkpoint;
  /// The run's .pvd collections, shared by its vtk stages and frames (null: none shared).
  VtkCollections* vtk_collections = nullptr;
  /// A VTK frame of the model every this many steps of cycling (0 = none), written by
  /// write_vtk_frame; on the step count, as history rows, so that a resumed run writes the same.
  std::uint64_t vtk_interval = 0;
  std::function<void(const Simulation&)> write_vtk_frame;
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string type() const = 0;
  /// Runs the stage; returns what it reports in summary.json.
  virtual nlohmann::json run(StageContext& ctx) = 0;
  /// The largest full-size radius this stage adds (a pack stage); 0 for the others.
  virtual double largest_radius() const { return 0.0; }
  /// The radius of the hole this stage drills (a drill stage); a later breakout stage defaults to it.
  virtual std::optional<double> drilled_radius() const { return std::nullopt; }
  /// Geometric checks that need no cycling, made when the scenario is parsed (so `run` and
  /// `validate` refuse the same mistakes before anything runs): `prototype` holds the walls and,
  /// from a specimen, its balls; `largest_radius` is the largest ball the run will hold.
  /// Throws InputError naming the key.
  virtual void check_before_run(const Simulation& prototype, double largest_radius) const {
    (void)prototype, (void)largest_radius;
  }
  std::string name;
};

/// Thrown out of a stage, and on out of run_scenario, when SIGINT/SIGTERM stopped the run after
/// writing a checkpoint.
struct RunInterrupted {
  int signal = 0;
  std::filesystem::path checkpoint;
};

}  // namespace dembreak
