#pragma once
// Every described scenario parameter (io/ParameterTable.h), in the order of the reference.
#include <string>
#include <vector>

#include "io/ParameterTable.h"

namespace dembreak {

std::vector<DescribedParameter> scenario_parameters();
/// The markdown table of docs/user-guide.md's "Scenario reference" (`dembreak describe-parameters`).
std::string scenario_parameters_markdown();

}  // namespace dembreak
