#pragma once
// What a run writes beside its stages' files: psd.csv after every stage, and at the end cracks.csv,
// crushing.csv and summary.json (docs/user-guide.md, "Outputs").
#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/Scenario.h"

namespace dembreak {

/// psd.csv: the grain-size curve of the current specimen, with the last pack stage's law.
void write_size_curve(const std::filesystem::path& path, const Simulation& sim, const nlohmann::json& stages);

/// cracks.csv, crushing.csv and summary.json of the finished run (`stages`: the stage reports);
/// returns the summary.
nlohmann::json write_run_summary(const Scenario& sc, const std::filesystem::path& out_dir,
                                 const nlohmann::json& stages);

}  // namespace dembreak
