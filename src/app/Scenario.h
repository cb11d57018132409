#pragma once
// A scenario: global settings plus a list of stages run in order. Parsing validates every key
// (name, type, range, unknown keys) before anything runs; the parsed table, with all defaults
// filled in, is the resolved scenario written next to the results.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/Random.h"
#include "engine/Simulation.h"
#include "io/Config.h"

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
};

class Stage {
 public:
  virtual ~Stage() = default;
  virtual std::string type() const = 0;
  /// Runs the stage; returns what it reports in summary.json.
  virtual nlohmann::json run(StageContext& ctx) = 0;
  std::string name;
};

struct Scenario {
  toml::table table;  ///< resolved
  std::uint64_t seed = 1;
  std::uint64_t history_interval = 100;
  Simulation prototype;  ///< settings and walls; no particles yet
  std::vector<std::unique_ptr<Stage>> stages;
};

/// Parses and validates a scenario file with `--set` overrides applied.
Scenario load_scenario(const std::filesystem::path& file, const std::vector<std::string>& overrides);
Scenario parse_scenario(toml::table table, const std::string& file_label);

struct RunOptions {
  std::filesystem::path out_dir;
  bool progress = false;
};

/// Runs every stage; writes summary.json, history.csv and scenario.resolved.toml to out_dir.
nlohmann::json run_scenario(Scenario& scenario, const RunOptions& options);

}  // namespace dembreak
