#include "sweep/SweepTable.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

namespace dembreak {

namespace {

std::optional<nlohmann::json> read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) return std::nullopt;
  return j;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (const char ch : s) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
  return q + "\"";
}

/// A JSON value as a cell: numbers in full (the table equals the summaries to the last bit),
/// null or absent as an empty cell.
std::string cell(const nlohmann::json* v) {
  if (!v || v->is_null()) return "";
  if (v->is_boolean()) return v->get<bool>() ? "true" : "false";
  if (v->is_number_unsigned()) return fmt::format("{}", v->get<std::uint64_t>());
  if (v->is_number_integer()) return fmt::format("{}", v->get<std::int64_t>());
  if (v->is_number()) return fmt::format("{:.17g}", v->get<double>());
  if (v->is_string()) return csv_text(v->get<std::string>());
  return csv_text(v->dump());
}

const nlohmann::json* at(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* v = &j;
  for (const char* key : path) {
    if (!v->is_object() || !v->contains(key)) return nullptr;
    v = &(*v)[key];
  }
  return v;
}

/// The facing walls' separation along an axis in the final state (W of W/2a, the slab's
/// thickness), from their positions in summary.json; empty without box walls.
std::string specimen_size(const nlohmann::json& summary, const char* lo, const char* hi, int axis) {
  const nlohmann::json* a = at(summary, {"walls", lo, "position_m"});
  const nlohmann::json* b = at(summary, {"walls", hi, "position_m"});
  if (!a || !b || !a->is_array() || !b->is_array()) return "";
  const auto k = static_cast<std::size_t>(axis);
  return fmt::format("{:.17g}", (*b)[k].get<double>() - (*a)[k].get<double>());
}

}  // namespace

const std::vector<std::string>& sweep_metric_columns() {
  static const std::vector<std::string> columns{
      "band_found",           "length_m",          "length_over_radius",      "width_mean_m",
      "width_sd_m",           "band_porosity",     "band_porosity_before",    "initial_porosity",
      "broken_bonds_tension", "broken_bonds_shear", "crushed_in_band",        "crushed_total",
      "crushed_before_drilling", "orientation_deg", "far_field_x_Pa",         "far_field_y_Pa",
      "far_field_z_Pa",       "hole_radius_m",     "threshold",               "specimen_size_x_m",
      "specimen_size_y_m",    "specimen_size_z_m", "mean_grain_diameter_m",   "wall_clock_s",
      "folder"};
  return columns;
}

SweepTable collect_sweep(const SweepPlan& plan, const SweepResolver& resolve) {
  SweepTable table;
  table.csv = "case";
  for (const SweepParameter& p : plan.parameters) table.csv += fmt::format(",{}", csv_text(p.column()));
  for (const std::string& c : sweep_metric_columns()) table.csv += fmt::format(",{}", c);
  table.csv += '\n';
  for (const std::size_t index : plan.case_runs) {
    const SweepRun& run = plan.runs[index];
    if (!sweep_run_complete(plan, run)) {
      table.notes.push_back(fmt::format("{}: not finished", run.name));
      continue;
    }
    const SweepFolder folder = sweep_folder_state(run, resolve);
    if (folder == SweepFolder::other) {
      table.notes.push_back(fmt::format("{}: left out: its folder holds a run of another scenario than the sweep "
                                        "file asks for now (run the sweep again to redo it)",
                                        run.name));
      continue;
    }
    if (folder == SweepFolder::unresolved)
      table.notes.push_back(fmt::format("{}: kept, but not checked against the sweep file: {}", run.name,
                                        resolve(run).error));
    const nlohmann::json summary = *read_json(run.dir / "summary.json");
    const nlohmann::json& b = summary.at("breakout");
    std::string row = csv_text(run.name);
    const auto put = [&](const std::string& text) {
      row += ',';
      row += text;
    };
    const auto add = [&](const nlohmann::json* v) { put(cell(v)); };
    const SweepCase& c = plan.cases[run.case_index];
    for (const auto& v : c.values) put(v ? csv_text(v->cell) : std::string());
    for (const char* key : {"band_found", "length_m", "length_over_radius", "width_mean_m", "width_sd_m",
                            "band_porosity", "band_porosity_before", "initial_porosity", "broken_bonds_tension",
                            "broken_bonds_shear", "crushed_in_band", "crushed_total"})
      add(at(b, {key}));
    // Crushed before drilling: the whole run's less those after the pre-drilling state P.
    const nlohmann::json* whole = at(b, {"whole_run", "crushed"});
    const nlohmann::json* after = at(b, {"crushed_total"});
    put(whole && after && whole->is_number() && after->is_number()
            ? fmt::format("{}", whole->get<std::int64_t>() - after->get<std::int64_t>())
            : std::string());
    add(at(b, {"orientation_deg"}));
    for (const char* axis : {"x", "y", "z"}) add(at(b, {"far_field_Pa", axis}));
    add(at(b, {"analysis", "hole_radius_m"}));
    add(at(b, {"threshold"}));
    put(specimen_size(summary, "xmin", "xmax", 0));
    put(specimen_size(summary, "ymin", "ymax", 1));
    put(specimen_size(summary, "zmin", "zmax", 2));
    const nlohmann::json* r_eq = at(summary, {"specimen", "size_distribution", "equivalent_radius_m"});
    put(r_eq && r_eq->is_number() ? fmt::format("{:.17g}", 2.0 * r_eq->get<double>()) : std::string());
    // timing.json holds the stages this case's last process ran; a resumed case adds the
    // processes before it, as the sweep measured them (case.json).
    std::string seconds;
    if (const auto timing = read_json(run.dir / "timing.json"); timing && timing->is_array()) {
      double s = 0.0;
      for (const auto& stage : *timing) s += stage.value("seconds", 0.0);
      if (const auto record = read_json(run.dir / "case.json"); record && record->is_object())
        s += record->value("earlier_wall_clock_s", 0.0);
      seconds = fmt::format("{:.3f}", s);
    }
    put(seconds);
    put(csv_text(std::filesystem::relative(run.dir, plan.out).string()));
    table.csv += row;
    table.csv += '\n';
    ++table.rows;
  }
  return table;
}

}  // namespace dembreak
