// The `crushing_onset` stage: the mean stress at which given fractions of the grains had crushed.
#include <fmt/format.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <vector>

#include "core/Error.h"
#include "io/ParameterReader.h"
#include "stage/HistoryWriter.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"

namespace dembreak {

namespace {

/// The mean stress at which given fractions of the grains had crushed: the model's grain-crushing
/// pressure, to set beside a laboratory P* (a hydrostatic test) or a far field's mean stress. Read
/// from the run's history rows (history.csv's `crushed` column against the mean of its wall
/// stresses), linear between the two rows that bracket each fraction, so its resolution is the
/// history interval.
class CrushingOnsetStage final : public Stage {
 public:
  std::vector<double> fractions{0.01, 0.1};
  std::string type() const override { return "crushing_onset"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::string& text = ctx.history.text();
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    std::vector<std::size_t> stress_columns;
    std::size_t crushed_column = 0, step_column = 0, column = 0;
    for (std::size_t s0 = 0, e; s0 <= line.size(); s0 = e + 1, ++column) {
      e = std::min(line.find(',', s0), line.size());
      const std::string header = line.substr(s0, e - s0);
      if (header.rfind("stress_", 0) == 0) stress_columns.push_back(column);
      if (header == "crushed") crushed_column = column;
      if (header == "step") step_column = column;
    }
    if (stress_columns.empty() || crushed_column == 0)
      throw InputError(fmt::format("stage '{}': history.csv has no wall stress or crushed columns: the run needs "
                                   "walls and history rows ([output] history_interval > 0)",
                                   ctx.stage_name));
    struct Row {
      double step, mean_stress, crushed;
    };
    std::vector<Row> rows;
    std::vector<std::string> fields;
    while (std::getline(in, line)) {
      fields.clear();
      for (std::size_t s0 = 0, e; s0 <= line.size(); s0 = e + 1) {
        e = std::min(line.find(',', s0), line.size());
        fields.push_back(line.substr(s0, e - s0));
      }
      double mean = 0.0;
      for (const std::size_t c : stress_columns) mean += std::stod(fields.at(c));
      rows.push_back({std::stod(fields.at(step_column)), mean / static_cast<double>(stress_columns.size()),
                      std::stod(fields.at(crushed_column))});
    }
    const double grains = static_cast<double>(ctx.sim.particles.size());
    nlohmann::json onset = nlohmann::json::array();
    for (const double f : fractions) {
      nlohmann::json e{{"fraction", f}, {"crushed", f * grains}, {"mean_stress_Pa", nullptr}, {"step", nullptr}};
      for (std::size_t k = 0; k < rows.size(); ++k) {
        if (rows[k].crushed < f * grains) continue;
        double t = 1.0;
        if (k > 0 && rows[k].crushed > rows[k - 1].crushed)
          t = (f * grains - rows[k - 1].crushed) / (rows[k].crushed - rows[k - 1].crushed);
        const Row& lo = k > 0 ? rows[k - 1] : rows[k];
        e["mean_stress_Pa"] = lo.mean_stress + t * (rows[k].mean_stress - lo.mean_stress);
        e["step"] = lo.step + t * (rows[k].step - lo.step);
        break;
      }
      onset.push_back(e);
    }
    return {{"grains", ctx.sim.particles.size()},
            {"crushed", ctx.sim.crushing.events.size()},
            {"history_rows", rows.size()},
            {"onset", onset}};
  }
};

constexpr std::array<ParameterInfo, 1> crushing_onset_parameters{{
    default_from(list_parameter("fractions", Dimension::dimensionless, "", {0.0, 1.0, true, false},
                                Range::closed(1e-4, 1.0),
                                "the crushed fractions of the grains whose onset (step, wall stresses) is reported"),
                 "[0.01, 0.1]"),
}};

}  // namespace

std::unique_ptr<Stage> make_crushing_onset_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<CrushingOnsetStage>();
  if (cfg.has("fractions")) s->fractions = read_list_parameter(cfg, crushing_onset_parameters[0]);
  return s;
}

void describe_crushing_onset_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`crushing_onset`", crushing_onset_parameters);
}

}  // namespace dembreak
