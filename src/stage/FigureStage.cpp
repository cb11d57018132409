// The `figure` stage: a plotting script of tools/ run on a CSV of this run.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/Error.h"
#include "io/AtomicFile.h"
#include "measure/Measurement.h"
#include "stage/HistoryWriter.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

void replace_all(std::string& text, const std::string& key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size()))
    text.replace(at, key.size(), value);
}

/// The title with {stress_x_MPa}, {stress_y_MPa} and {stress_z_MPa} replaced by the stress on the
/// plane walls normal to that axis when the figure is drawn (their servo target where one holds
/// them, else the stress they carry; docs/model.md §4.3–4.4), and {size_x_cm}, {size_y_cm},
/// {size_z_cm} by the specimen's size as the measurements take it (lateral_extent and
/// specimen_height: the walls' distance, else the domain's), so that a title stays true when
/// `--set` or a sweep changes the far field or the specimen. An axis without plane walls keeps its
/// stress placeholder.
std::string title_with_stresses(std::string title, const Simulation& sim) {
  const LateralExtent e = lateral_extent(sim);
  const double size[3] = {e.box[2] - e.box[0], e.box[3] - e.box[1], specimen_height(sim)};
  for (int axis = 0; axis < 3; ++axis) {
    if (const auto stress = axis_wall_stress(sim, axis, true))
      replace_all(title, fmt::format("{{stress_{}_MPa}}", "xyz"[axis]), fmt::format("{:.4g}", *stress / 1e6));
    replace_all(title, fmt::format("{{size_{}_cm}}", "xyz"[axis]), fmt::format("{:.3g}", size[axis] * 100.0));
  }
  return title;
}

/// Runs a plotting script of tools/ (matplotlib) on a CSV of this run, like the study's figures.
class FigureStage final : public Stage {
 public:
  std::string script, input, output, title;
  std::string type() const override { return "figure"; }
  nlohmann::json run(StageContext& ctx) override {
    const std::string python = plot_python();
    auto quote = [](const std::string& v) {
      std::string q = "'";
      for (const char ch : v) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      return q + "'";
    };
    // history.csv appears only when the run has finished (HistoryWriter): plot the rows so far
    // from a temporary copy.
    const bool history = input == "history.csv";
    const std::filesystem::path source = history ? ctx.out_dir / ".figure-history.csv" : ctx.out_dir / input;
    if (history) write_file_atomically(source, ctx.history.text());
    const std::string drawn_title = title_with_stresses(title, ctx.sim);
    const std::string cmd = fmt::format("{} {} {} {} {}", quote(python),
                                        quote((tools_dir() / ("plot_" + script + ".py")).string()),
                                        quote(source.string()), quote((ctx.out_dir / output).string()),
                                        quote(drawn_title));
    const int rc = std::system(cmd.c_str());
    if (history) std::filesystem::remove(source);
    if (rc != 0)
      throw SimulationError(fmt::format("stage '{}': the plot script failed (status {}): {}; it needs python3 with "
                                        "matplotlib (Debian: python3-matplotlib; or set DEMBREAK_PYTHON)",
                                        name, rc, cmd));
    return {{"figure", output}, {"title", drawn_title}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_figure_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<FigureStage>();
  s->script = cfg.choice("script", std::nullopt,
                         {"wall_stress", "radial_profile", "breakout_section", "bond_density", "psd", "triaxial",
                          "delta_porosity", "history"});
  s->input = cfg.run_file_name("input", std::nullopt);
  s->output = cfg.output_name("output", std::nullopt);
  s->title = cfg.string("title", "");
  return s;
}

}  // namespace dembreak
