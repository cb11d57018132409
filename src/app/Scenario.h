#pragma once
// A scenario: global settings plus a list of stages run in order. Parsing validates every key
// (name, type, range, unknown keys) before anything runs; the parsed table, with all defaults
// filled in, is the resolved scenario written next to the results.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/VtkOutput.h"
#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/Config.h"
#include "io/StageState.h"

namespace dembreak {

class Progress;
class HistoryWriter;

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
  /// The stage's own progress record (app/StageProgress.h) kept in checkpoints, so a resumed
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

struct Scenario {
  toml::table table;  ///< resolved
  std::uint64_t seed = 1;
  std::uint64_t history_interval = 100;
  std::uint64_t checkpoint_interval = 0;
  bool keep_checkpoints = false;
  /// [output] vtk_interval and the frames' files (vtk_directory, vtk_collection, vtk_format,
  /// vtk_compress, vtk_contacts).
  std::uint64_t vtk_interval = 0;
  VtkOutput vtk_frames;
  std::string specimen;  ///< checkpoint the model starts from (empty: from nothing)
  Simulation prototype;  ///< settings and walls; no particles yet
  std::vector<std::unique_ptr<Stage>> stages;
  /// Values outside their plausible ranges (io/ParameterTable.h), "FILE:LINE:COLUMN: key: …":
  /// printed on stderr when the scenario runs or is validated, and listed in summary.json.
  std::vector<std::string> input_warnings;
};

/// Prints each input warning as one line "dembreak: warning: …" on stderr.
void print_input_warnings(const Scenario& sc);

/// Parses and validates a scenario file with `--set` overrides applied.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides);
Scenario parse_scenario(toml::table table, const std::string& file_label);

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = false;
  std::filesystem::path resume;  ///< checkpoint of this scenario to continue from
};

/// Thrown out of run_scenario when SIGINT/SIGTERM stopped the run after writing a checkpoint.
struct RunInterrupted {
  int signal = 0;
  std::filesystem::path checkpoint;
};

/// scenario.resolved.toml as a run writes it: the resolved table under its header line. A sweep
/// compares a folder's file with it to tell whether the folder holds this run.
std::string resolved_scenario_text(const Scenario& scenario);

/// summary.json's `format_version` (docs/user-guide.md, "Output format changes"): 2 since every
/// dimensioned output column and summary key carries its unit (2026-12-22); files without the key
/// are format 1.
inline constexpr int summary_format_version = 2;

/// Runs every stage; writes summary.json, history.csv and scenario.resolved.toml to out_dir.
nlohmann::json run_scenario(Scenario& scenario, const RunOptions& options);

}  // namespace dembreak
