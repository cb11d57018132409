// The scenario reference of the described parameters (`dembreak describe-parameters`), the table
// between the markers of docs/user-guide.md (ctest docs.parameter_reference).
#include "app/ParameterReference.h"

#include "app/MaterialParameters.h"
#include "breakout/BreakoutParameterTable.h"
#include "crushing/CrushingParameters.h"
#include "engine/EngineParameters.h"
#include "specimen/SpecimenParameters.h"
#include "stage/StageParameters.h"
#include "triaxial/TriaxialParameters.h"

namespace dembreak {

std::vector<DescribedParameter> scenario_parameters() {
  std::vector<DescribedParameter> rows;
  describe_parameters(rows, "`[material]`", material_parameters);
  describe_parameters(rows, "`[integration]`", integration_parameters);
  describe_parameters(rows, "`[neighbor]`", neighbor_parameters);
  describe_parameters(rows, "`[crushing]`", crushing_parameters);
  describe_parameters(rows, "`pack`", pack_parameters);
  describe_expand_parameters(rows);
  describe_parameters(rows, "`bond`", bond_parameters);
  rows.push_back({"`servo`", servo_target_parameter, 0.0});
  describe_parameters(rows, "`servo`", servo_parameters);
  describe_parameters(rows, "`servo`, `remove_floaters`", equilibrium_parameters);
  describe_remove_floaters_parameters(rows);
  describe_drill_parameters(rows);
  describe_parameters(rows, "`triaxial`", triaxial_parameters);
  describe_parameters(rows, "`breakout`", breakout::breakout_parameters);
  return rows;
}

std::string scenario_parameters_markdown() { return parameters_markdown(scenario_parameters()); }

}  // namespace dembreak
