#pragma once
// Every described scenario parameter (io/ParameterTable.h), in the order of the reference.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/Simulation.h"
#include "io/ParameterTable.h"

namespace dembreak {

std::vector<DescribedParameter> scenario_parameters();
/// The markdown table of docs/user-guide.md's "Scenario reference" (`dembreak describe-parameters`).
std::string scenario_parameters_markdown();

/// The described settings of the model as they stand (summary.json's `settings_at_end`), by key in
/// SI units: [integration], [neighbor] and [crushing], which a run started from a specimen takes
/// from its checkpoint and stages may change.
nlohmann::json settings_at_end(const Simulation& sim);

}  // namespace dembreak
