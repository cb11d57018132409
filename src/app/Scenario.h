#pragma once
// A scenario: global settings plus a list of stages run in order. Parsing (app/ScenarioParser.cpp)
// validates every key (name, type, range, unknown keys) before anything runs; the parsed table,
// with all defaults filled in, is the resolved scenario written next to the results. The runner
// (app/ScenarioRunner.cpp) runs the stages (stage/Stage.h) and writes the summary
// (app/RunSummary.cpp). RunInterrupted, which run_scenario throws on a signal, is stage/Stage.h's.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/Simulation.h"
#include "io/Config.h"
#include "stage/Stage.h"
#include "stage/VtkOutput.h"

namespace dembreak {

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
