// The calibration search. Every iteration runs the base scenario (with its `triaxial` stage)
// with all micro-parameters at their current values and reads the macro-properties from
// summary.json → triaxial. Then one parameter moves, that of the next target (in file order,
// round-robin after the last one moved) not yet within its tolerance, by calibration_step
// (Calibration.h): a Newton step in log space with the elasticity of the latest evaluation pair
// in which only that parameter changed. The other parameters change between a parameter's moves,
// so a pair in which they did would mix their effects with this one's (a first version did, and
// read the drop of c caused by a K_n/K_s step as a negative response to the bond strength); the
// alternation corrects the coupling. The search is a function of the evaluated history only, so
// a rerun replays it and reuses every finished iteration_<k>/ whose parameters match.
#include "app/Calibration.h"

#include <fmt/format.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "app/Scenario.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/Config.h"
#include "io/JsonFile.h"

namespace dembreak {

namespace {

/// A macro-property a target may name: its name in the calibration file, its key in summary.json
/// → triaxial (a peak entry's, or the Mohr–Coulomb fit's), and the dimension of its value.
struct PropertyInfo {
  const char* name;
  const char* key;
  Dimension dimension;
  bool per_confinement;  ///< read from one peak entry (sigma3), not from the fit
};
constexpr PropertyInfo properties[] = {
    {"E50", "E50_Pa", Dimension::stress, true},
    {"poisson", "poisson", Dimension::dimensionless, true},
    {"poisson_bulk", "poisson_bulk", Dimension::dimensionless, true},
    {"E10", "E10_Pa", Dimension::stress, true},
    {"poisson_10", "poisson_10", Dimension::dimensionless, true},
    {"poisson_bulk_10", "poisson_bulk_10", Dimension::dimensionless, true},
    {"peak_sigma1", "peak_sigma1_Pa", Dimension::stress, true},
    {"uniaxial_strength", "uniaxial_strength_Pa", Dimension::stress, false},
    {"cohesion", "cohesion_Pa", Dimension::stress, false},
    {"friction_angle", "friction_angle_deg", Dimension::angle, false},
};

struct Target {
  PropertyInfo info;
  double value = 0.0;
  std::optional<double> sigma3;  ///< confinement of a per-confinement property (default: the first)
  double tolerance = 0.05;       ///< relative
  std::string parameter;         ///< a --set path of the base scenario
  Dimension parameter_dimension = Dimension::dimensionless;  ///< of its value (min, max, start)
  double min = 0.0, max = 0.0, start = 0.0;
  std::string label() const {
    return sigma3 ? fmt::format("{}@{:g}MPa", info.name, *sigma3 / 1e6) : std::string(info.name);
  }
  /// Its property's column in calibration.csv: the summary key, so with its unit (`peak_sigma1_Pa@2MPa`).
  std::string column() const {
    return sigma3 ? fmt::format("{}@{:g}MPa", info.key, *sigma3 / 1e6) : std::string(info.key);
  }
  /// Its parameter's column: the --set path with the unit of its SI value (`…tensile_strength_Pa`).
  std::string parameter_column() const {
    switch (parameter_dimension) {
      case Dimension::stress: return parameter + "_Pa";
      case Dimension::length: return parameter + "_m";
      case Dimension::angle: return parameter + "_deg";
      default: return parameter;
    }
  }
};

struct CalibrationFile {
  std::filesystem::path scenario;
  std::vector<std::string> fixed_overrides;
  std::uint64_t max_iterations = 12;
  std::vector<Target> targets;
};

CalibrationFile parse_calibration(const std::filesystem::path& file) {
  toml::table table = parse_toml_file(file);
  Config root(table, "", std::make_shared<const std::string>(file.string()));
  CalibrationFile c;
  c.scenario = root.input_path("scenario", std::nullopt);
  if (!std::filesystem::exists(c.scenario)) root.fail("scenario", fmt::format("no file '{}'", c.scenario.string()));
  c.fixed_overrides = root.string_list("set", {});
  c.max_iterations = static_cast<std::uint64_t>(root.integer("max_iterations", 12, 1, 1000));
  for (Config t : root.array_of_tables("targets")) {
    Target g;
    const std::string name =
        t.choice("property", std::nullopt,
                 {"E50", "poisson", "poisson_bulk", "E10", "poisson_10", "poisson_bulk_10", "peak_sigma1",
                  "uniaxial_strength", "cohesion", "friction_angle"});
    for (const PropertyInfo& p : properties)
      if (name == p.name) g.info = p;
    g.value = t.quantity("value", g.info.dimension, std::nullopt);
    if (t.has("sigma3")) {
      if (!g.info.per_confinement)
        t.fail("sigma3", fmt::format("'{}' comes from the Mohr-Coulomb fit of all confinements, not one", name));
      g.sigma3 = t.quantity("sigma3", Dimension::stress, std::nullopt, Range::non_negative());
    }
    g.tolerance = t.number("tolerance", 0.05, {0.0, 1.0, true, true});
    g.parameter = t.string("parameter", std::nullopt);
    for (const Target& other : c.targets)
      if (other.parameter == g.parameter)
        t.fail("parameter", fmt::format("'{}' already calibrates {}; give each target its own parameter", g.parameter,
                                        other.label()));
    const std::string dim_name = t.choice("dimension", "dimensionless", {"dimensionless", "stress", "length", "angle"});
    const Dimension dim = dim_name == "stress"   ? Dimension::stress
                          : dim_name == "length" ? Dimension::length
                          : dim_name == "angle"  ? Dimension::angle
                                                 : Dimension::dimensionless;
    g.parameter_dimension = dim;
    g.min = t.quantity("min", dim, std::nullopt);
    g.max = t.quantity("max", dim, std::nullopt);
    if (!(g.max > g.min)) t.fail("max", fmt::format("{} must exceed min = {}", g.max, g.min));
    g.start = t.quantity("start", dim, g.min > 0.0 ? std::sqrt(g.min * g.max) : 0.5 * (g.min + g.max),
                         Range::closed(g.min, g.max));
    t.finish();
    c.targets.push_back(g);
  }
  if (c.targets.empty()) root.fail("targets", "give at least one [[targets]] table");
  root.finish();
  return c;
}

/// The target's property from a summary.json's triaxial block; empty with the reason otherwise.
std::optional<double> measure(const nlohmann::json& block, const Target& t, std::string& why) {
  const char* key = t.info.key;
  if (!t.info.per_confinement) {
    if (!block.contains(key)) {
      why = "no Mohr-Coulomb fit (it needs peaks at two or more confining stresses with N > 1 and C0 >= 0)";
      return std::nullopt;
    }
    return block[key].get<double>();
  }
  for (const auto& peak : block["peaks"])
    if (!t.sigma3 || std::abs(peak["sigma3_Pa"].get<double>() - *t.sigma3) <= 1e-9 * std::max(1.0, *t.sigma3)) {
      if (!peak.contains(key)) {
        why = fmt::format("the triaxial stage's peak entry has no '{}' (a summary.json of an older dembreak?)", key);
        return std::nullopt;
      }
      return peak[key].get<double>();
    }
  why = fmt::format("the triaxial stage has no confining stress of {:g} MPa", t.sigma3.value_or(0.0) / 1e6);
  return std::nullopt;
}

using Evaluation = CalibrationEvaluation;

double relative_miss(double y, const Target& t) { return std::abs(y - t.value) / std::max(std::abs(t.value), 1e-300); }

/// One iteration: reuses iteration_<k>/ when it finished with these parameters, else runs it.
Evaluation evaluate(const CalibrationFile& c, const std::filesystem::path& out, std::uint64_t k,
                    const std::vector<double>& parameters, bool quiet) {
  const std::filesystem::path dir = out / fmt::format("iteration_{}", k);
  // What the run depends on besides files it names: the parameters, every override and the base
  // scenario's text. A changed specimen file behind the same path is not seen (delete the folder).
  nlohmann::json wanted = nlohmann::json::object();
  for (std::size_t j = 0; j < c.targets.size(); ++j) wanted["parameters"][c.targets[j].parameter] = parameters[j];
  wanted["overrides"] = c.fixed_overrides;
  {
    std::ifstream base(c.scenario);
    std::ostringstream text;
    text << base.rdbuf();
    wanted["scenario_text"] = text.str();
  }
  const std::filesystem::path stamp = dir / "calibration_parameters.json";
  bool reuse = false;
  if (std::filesystem::exists(dir / "summary.json") && std::filesystem::exists(stamp)) {
    std::ifstream in(stamp);
    reuse = nlohmann::json::parse(in, nullptr, false) == wanted;
  }
  if (!reuse) {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    std::vector<std::string> overrides = c.fixed_overrides;
    for (std::size_t j = 0; j < c.targets.size(); ++j)
      overrides.push_back(fmt::format("{}={:.17g}", c.targets[j].parameter, parameters[j]));
    Scenario sc = load_scenario(c.scenario, overrides);
    RunOptions ro;
    ro.out_dir = dir;
    ro.progress = !quiet && isatty(STDERR_FILENO);
    (void)run_scenario(sc, ro);
    // Written last: an iteration counts as finished only with its summary and this stamp.
    write_file_atomically(stamp, wanted.dump(2) + "\n");
  }
  const nlohmann::json summary = read_json_file(dir / "summary.json");
  if (!summary.contains("triaxial"))
    throw InputError(fmt::format("scenario '{}' has no triaxial stage: calibration reads summary.json → triaxial",
                                 c.scenario.string()));
  Evaluation e;
  e.parameters = parameters;
  for (const Target& t : c.targets) {
    std::string why;
    const std::optional<double> y = measure(summary["triaxial"], t, why);
    if (!y) throw SimulationError(fmt::format("iteration {}: no {}: {}", k, t.label(), why));
    e.values.push_back(*y);
    e.worst_miss = std::max(e.worst_miss, relative_miss(*y, t));
  }
  return e;
}

void write_outputs(const CalibrationFile& c, const std::filesystem::path& out, const std::vector<Evaluation>& history,
                   const std::vector<std::string>& moved, bool met) {
  std::string csv = "iteration";
  for (const Target& t : c.targets) csv += fmt::format(",{}", t.parameter_column());
  for (const Target& t : c.targets) csv += fmt::format(",{}", t.column());
  csv += ",max_relative_miss,moved_next\n";
  std::size_t best = 0;
  for (std::size_t k = 0; k < history.size(); ++k) {
    csv += fmt::format("{}", k);
    for (const double v : history[k].parameters) csv += fmt::format(",{:.9g}", v);
    for (const double v : history[k].values) csv += fmt::format(",{:.9g}", v);
    csv += fmt::format(",{:.6g},{}\n", history[k].worst_miss, k < moved.size() ? moved[k] : "");
    if (history[k].worst_miss < history[best].worst_miss) best = k;
  }
  write_file_atomically(out / "calibration.csv", csv);
  std::string frag = fmt::format(
      "# dembreak calibrate: the best parameters found ({}), iteration {} of {}, largest relative miss {:.4g}.\n"
      "# Pass them to `dembreak run {}` as --set options, or write them into the scenario.\n",
      met ? "every target met" : "NOT every target met", best, history.size(), history[best].worst_miss,
      c.scenario.filename().string());
  frag += "overrides = [\n";
  for (const std::string& o : c.fixed_overrides) frag += fmt::format("  \"{}\",\n", o);
  for (std::size_t j = 0; j < c.targets.size(); ++j)
    frag += fmt::format("  \"{}={:.9g}\",\n", c.targets[j].parameter, history[best].parameters[j]);
  frag += "]\n\n[properties]  # measured at that iteration, SI (angles in degrees)\n";
  for (std::size_t j = 0; j < c.targets.size(); ++j)
    frag += fmt::format("\"{}\" = {{ value = {:.9g}, target = {:.9g} }}\n", c.targets[j].label(),
                        history[best].values[j], c.targets[j].value);
  write_file_atomically(out / "calibrated.toml", frag);
  // For the analytic comparisons' properties_from (MaterialProperties.h): the best iteration's run.
  const nlohmann::json index{{"best_iteration", best},
                             {"best_summary", fmt::format("iteration_{}/summary.json", best)},
                             {"every_target_met", met},
                             {"max_relative_miss", history[best].worst_miss},
                             {"iterations", history.size()}};
  write_file_atomically(out / "calibration.json", index.dump(2) + "\n");
}

}  // namespace

CalibrationStep calibration_step(const std::vector<CalibrationEvaluation>& history, std::size_t j, double target,
                                 double lo, double hi) {
  const CalibrationEvaluation& now = history.back();
  const double p1 = now.parameters[j], y1 = now.values[j];
  const auto others_equal = [j](const CalibrationEvaluation& a, const CalibrationEvaluation& b) {
    for (std::size_t i = 0; i < a.parameters.size(); ++i)
      if (i != j && a.parameters[i] != b.parameters[i]) return false;
    return true;
  };
  // The latest clean pair: consecutive evaluations that differ in parameter j only.
  const CalibrationEvaluation *a = nullptr, *b = nullptr;
  for (std::size_t k = history.size() - 1; k >= 1 && !a; --k)
    if (history[k].parameters[j] != history[k - 1].parameters[j] && others_equal(history[k], history[k - 1])) {
      a = &history[k - 1];
      b = &history[k];
    }
  const bool logarithmic = p1 > 0.0 && y1 > 0.0 && target > 0.0 &&
                           (!a || (a->parameters[j] > 0.0 && b->parameters[j] > 0.0 && a->values[j] > 0.0 &&
                                   b->values[j] > 0.0));
  CalibrationStep step;
  double p = 0.0;
  if (logarithmic) {
    const double e = a ? std::log(b->values[j] / a->values[j]) / std::log(b->parameters[j] / a->parameters[j]) : 1.0;
    if (!(std::abs(e) >= calibration_min_elasticity)) {
      step.value = p1;
      step.stop = fmt::format("it does not respond to the parameter: {:.6g} → {:.6g} moved it from {:.6g} to {:.6g} "
                              "(elasticity {:.3g})",
                              a->parameters[j], b->parameters[j], a->values[j], b->values[j], e);
      return step;
    }
    // The first step is written p1 t / y1, so that calibrations begun before the clean-pair
    // rule replay their finished iterations to the last bit.
    p = a ? p1 * std::pow(target / y1, 1.0 / e) : p1 * target / y1;
    p = std::clamp(p, p1 / calibration_max_factor, p1 * calibration_max_factor);
  } else {
    // Linear scale: the clean pair's slope, else half the bounds' span towards the target.
    const double slope = a ? (b->values[j] - a->values[j]) / (b->parameters[j] - a->parameters[j]) : 0.0;
    if (a && !(slope != 0.0 && std::isfinite(slope))) {
      step.value = p1;
      step.stop = fmt::format("it does not respond to the parameter: {:.6g} → {:.6g} moved it from {:.6g} to {:.6g}",
                              a->parameters[j], b->parameters[j], a->values[j], b->values[j]);
      return step;
    }
    p = a ? p1 + (target - y1) / slope : p1 + (target > y1 ? 0.5 : -0.5) * (hi - lo);
  }
  // Bracket among the evaluations at the current values of the other parameters.
  const CalibrationEvaluation *below = nullptr, *above = nullptr;
  for (const CalibrationEvaluation& h : history) {
    if (!others_equal(h, now)) continue;
    const double y = h.values[j];
    if (y < target && (!below || y > below->values[j])) below = &h;
    if (y > target && (!above || y < above->values[j])) above = &h;
  }
  if (below && above) {
    const double pa = below->parameters[j], pb = above->parameters[j];
    if (!(p > std::min(pa, pb) && p < std::max(pa, pb))) p = 0.5 * (pa + pb);
  }
  step.value = std::clamp(p, lo, hi);
  if (step.value == p1)
    step.stop = p1 == lo || p1 == hi
                    ? fmt::format("the parameter is at its bound {:.6g} ([{:.6g}, {:.6g}]) and the search would go past it",
                                  p1, lo, hi)
                    : fmt::format("the search returned to the current value {:.6g}", p1);
  return step;
}

int run_calibration(const CalibrationOptions& o) {
  CalibrationFile c = parse_calibration(o.file);
  c.fixed_overrides.insert(c.fixed_overrides.end(), o.overrides.begin(), o.overrides.end());
  std::filesystem::create_directories(o.out_dir);
  std::vector<double> parameters;
  for (const Target& t : c.targets) parameters.push_back(t.start);
  std::vector<Evaluation> history;
  std::vector<std::string> moved;
  std::size_t last_moved = c.targets.size() - 1;
  for (std::uint64_t k = 0; k < c.max_iterations; ++k) {
    history.push_back(evaluate(c, o.out_dir, k, parameters, o.quiet));
    const Evaluation& e = history.back();
    if (!o.quiet) {
      std::string line = fmt::format("calibrate: iteration {}:", k);
      for (std::size_t j = 0; j < c.targets.size(); ++j)
        line += fmt::format(" {} = {:.6g} ({} {:.6g} / target {:.6g})", c.targets[j].parameter, parameters[j],
                            c.targets[j].label(), e.values[j], c.targets[j].value);
      std::cout << line << std::endl;
    }
    std::optional<std::size_t> next;
    for (std::size_t step = 1; step <= c.targets.size() && !next; ++step) {
      const std::size_t j = (last_moved + step) % c.targets.size();
      if (relative_miss(e.values[j], c.targets[j]) > c.targets[j].tolerance) next = j;
    }
    if (!next) {
      moved.emplace_back("");
      write_outputs(c, o.out_dir, history, moved, true);
      std::cout << fmt::format("calibrate: every target met after {} iterations; {}\n", k + 1,
                               (o.out_dir / "calibrated.toml").string());
      return 0;
    }
    const Target& t = c.targets[*next];
    const CalibrationStep step = calibration_step(history, *next, t.value, t.min, t.max);
    if (step.stop) {
      moved.emplace_back("");
      write_outputs(c, o.out_dir, history, moved, false);
      std::cerr << fmt::format(
          "dembreak: calibration stopped: target {} = {:.6g} is out of reach with {} (now {:.6g}, giving {:.6g}): {}. "
          "Widen the bounds or calibrate {} with another parameter; best parameters in {}\n",
          t.label(), t.value, t.parameter, parameters[*next], e.values[*next], *step.stop, t.label(),
          (o.out_dir / "calibrated.toml").string());
      return calibration_not_reached_exit_code;
    }
    const double p = step.value;
    parameters[*next] = p;
    last_moved = *next;
    moved.push_back(t.parameter);
    write_outputs(c, o.out_dir, history, moved, false);
  }
  std::string missed;
  for (std::size_t j = 0; j < c.targets.size(); ++j)
    if (relative_miss(history.back().values[j], c.targets[j]) > c.targets[j].tolerance)
      missed += fmt::format("{}{} ({:.6g} against {:.6g}, tolerance {:g})", missed.empty() ? "" : ", ",
                            c.targets[j].label(), history.back().values[j], c.targets[j].value, c.targets[j].tolerance);
  std::cerr << fmt::format(
      "dembreak: calibration stopped at max_iterations = {} with {} still off; best parameters in {}\n",
      c.max_iterations, missed, (o.out_dir / "calibrated.toml").string());
  return calibration_not_reached_exit_code;
}

}  // namespace dembreak
