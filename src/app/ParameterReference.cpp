// The scenario reference of the described parameters (`dembreak describe-parameters`), the table
// between the markers of docs/user-guide.md (ctest docs.parameter_reference).
#include "app/ParameterReference.h"

#include "app/MaterialParameters.h"
#include "app/ScenarioParameters.h"
#include "breakout/BreakoutParameterTable.h"
#include "crushing/CrushingParameters.h"
#include "engine/EngineParameters.h"
#include "specimen/SpecimenParameters.h"
#include "stage/StageParameters.h"
#include "triaxial/TriaxialParameters.h"

namespace dembreak {

std::vector<DescribedParameter> scenario_parameters() {
  std::vector<DescribedParameter> rows;
  describe_parameters(rows, "", seed_parameters);
  describe_parameters(rows, "`[domain]`", domain_parameters);
  describe_parameters(rows, "`[material]`", material_parameters);
  describe_parameters(rows, "`[[walls]]`", wall_parameters);
  describe_parameters(rows, "`[[walls]]`", wall_optional_parameters);
  describe_parameters(rows, "`[integration]`", integration_parameters);
  describe_parameters(rows, "`[integration]`", gravity_parameters);
  rows.push_back({"`[integration]`", timestep_parameter, 0.0, std::nullopt});
  describe_parameters(rows, "`[neighbor]`", neighbor_parameters);
  describe_parameters(rows, "`[output]`", output_parameters);
  describe_parameters(rows, "`[crushing]`", crushing_parameters);
  describe_parameters(rows, "`pack`", pack_parameters);
  describe_pack_stage_parameters(rows);
  describe_place_parameters(rows);
  describe_expand_parameters(rows);
  describe_parameters(rows, "`bond`", bond_parameters);
  describe_bond_distribution_parameters(rows);
  describe_cycle_parameters(rows);
  describe_move_wall_parameters(rows);
  describe_strain_cell_parameters(rows);
  describe_prescribe_parameters(rows);
  rows.push_back({"`servo`", servo_target_parameter, 0.0, std::nullopt});
  describe_parameters(rows, "`servo`", servo_parameters);
  describe_parameters(rows, "`servo`, `remove_floaters`", equilibrium_parameters);
  describe_remove_floaters_parameters(rows);
  describe_friction_parameters(rows);
  describe_bond_strength_parameters(rows);
  describe_crushing_onset_parameters(rows);
  rows.push_back({"`drill`, `breakout`, `measure`", vertical_axis_parameter, 0.0, std::nullopt});
  describe_drill_parameters(rows);
  describe_measure_parameters(rows);
  rows.push_back({"`triaxial`", confining_stresses_parameter, 0.0, std::nullopt});
  describe_parameters(rows, "`triaxial`", triaxial_parameters);
  describe_breakout_stage_parameters(rows);
  describe_parameters(rows, "`breakout`", breakout::breakout_parameters);
  describe_vtk_parameters(rows);
  return rows;
}

std::string scenario_parameters_markdown() { return parameters_markdown(scenario_parameters()); }

namespace {

template <class S, std::size_t N>
nlohmann::json values(const std::array<Parameter<S>, N>& parameters, const S& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const Parameter<S>& p : parameters) {
    if (p.vector) {
      const Vec3 v = s.*p.vector;
      j[std::string(p.info.key)] = {v.x, v.y, v.z};
    } else if (p.info.integer) {
      j[std::string(p.info.key)] = static_cast<std::int64_t>(p.value(s));
    } else {
      j[std::string(p.info.key)] = p.value(s);
    }
  }
  return j;
}

}  // namespace

nlohmann::json settings_at_end(const Simulation& sim) {
  nlohmann::json integration = values(integration_parameters, sim.integration);
  integration.update(values(gravity_parameters, sim.integration));
  integration["timestep"] = sim.integration.fixed_timestep > 0.0 ? nlohmann::json(sim.integration.fixed_timestep)
                                                                 : nlohmann::json("auto");
  nlohmann::json crushing = values(crushing_parameters, sim.crushing.settings);
  crushing["enabled"] = sim.crushing.settings.enabled;
  return {{"integration", integration},
          {"neighbor", values(neighbor_parameters, sim.neighbor)},
          {"crushing", crushing}};
}

}  // namespace dembreak
