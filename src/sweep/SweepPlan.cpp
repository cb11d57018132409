#include "sweep/SweepPlan.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>

#include "core/Error.h"
#include "io/Config.h"

namespace dembreak {

const char* sweep_run_kind_name(SweepRunKind kind) {
  switch (kind) {
    case SweepRunKind::genesis:
      return "genesis";
    case SweepRunKind::control:
      return "control";
    case SweepRunKind::case_run:
      return "case";
  }
  return "?";
}

std::string shell_quote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./:,@%") ==
                           std::string::npos)
    return text;
  std::string q = "'";
  for (const char ch : text) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

std::string shell_command(const std::vector<std::string>& words) {
  std::string line;
  for (const std::string& w : words) {
    if (!line.empty()) line += ' ';
    line += shell_quote(w);
  }
  return line;
}

std::vector<std::string> sweep_run_command(const SweepRun& run, const std::filesystem::path& exe, int threads) {
  std::vector<std::string> cmd{exe.string(), "run", run.scenario.string(), "--out", run.dir.string(), "--overwrite",
                               "--quiet"};
  if (threads > 0) cmd.insert(cmd.end(), {"--threads", std::to_string(threads)});
  for (const std::string& o : run.overrides) cmd.insert(cmd.end(), {"--set", o});
  return cmd;
}

namespace {

constexpr Dimension every_dimension[] = {
    Dimension::dimensionless, Dimension::length,    Dimension::stress, Dimension::force,
    Dimension::time,          Dimension::velocity,  Dimension::acceleration, Dimension::density,
    Dimension::stiffness,     Dimension::rate,      Dimension::angle,  Dimension::mass};

/// The dimension of a unit symbol of scenario values ("MPa", "mm") and its SI value.
std::optional<std::pair<Dimension, double>> unit_of(const std::string& unit) {
  for (const Dimension d : every_dimension) {
    std::string error;
    if (const auto v = parse_quantity("1 " + unit, d, error)) return std::pair{d, *v};
  }
  return std::nullopt;
}

/// A value shown in a folder name or a table cell: ten significant digits, so that "86.4 mm"
/// shows as 86.4 and not as the nearest double's 86.39999999999999.
std::string shown_number(double v) { return fmt::format("{:.10g}", v); }

/// Folder names hold letters, digits and . + - only: the same on every filesystem and shell.
std::string folder_safe(const std::string& text) {
  std::string out;
  for (const char ch : text)
    out += std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '+' || ch == '-' ? ch : '-';
  return out;
}

std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (ch == '\n') {
      out += "\\n";
    } else if (ch == '\t') {
      out += "\\t";
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      out += fmt::format("\\u{:04X}", static_cast<unsigned>(static_cast<unsigned char>(ch)));
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// Overrides as --set takes them: `dotted.key=value`.
void check_overrides(Config& cfg, std::string_view key, const std::vector<std::string>& overrides) {
  for (std::size_t k = 0; k < overrides.size(); ++k) {
    const auto eq = overrides[k].find('=');
    if (eq == std::string::npos || eq == 0)
      cfg.fail(key, fmt::format("element {} '{}' is not an override: expected dotted.key=value, as --set takes", k,
                                overrides[k]));
  }
}

/// One value of parameter `p`, written at `key` of `owner` (`element` names its place in a grid's
/// list): the TOML text the run gets, the label of folder names and the table cell.
SweepValue read_value(Config& owner, std::string_view key, const toml::node& written, const SweepParameter& p,
                      const std::string& element) {
  const auto fail = [&](const std::string& why) { owner.fail(key, element + why); };
  SweepValue v;
  const toml::node* node = &written;
  if (const toml::table* t = written.as_table()) {
    // { value = …, set = [...] }: overrides that go with this value (a hole's ratio_radius).
    for (const auto& [k, ignored] : *t)
      if (k.str() != "value" && k.str() != "set")
        fail(fmt::format("unknown key '{}' in a value table (allowed: value, set)", k.str()));
    node = t->get("value");
    if (!node) fail("a value table needs `value`");
    if (const toml::node* extra = t->get("set")) {
      const toml::array* a = extra->as_array();
      if (!a) fail("`set` of a value table is an array of overrides");
      for (const auto& e : *a) {
        if (!e.is_string()) fail("`set` of a value table is an array of strings (dotted.key=value)");
        const std::string o = *e.value<std::string>();
        const auto eq = o.find('=');
        if (eq == std::string::npos || eq == 0)
          fail(fmt::format("'{}' in `set` is not an override: expected dotted.key=value", o));
        v.extra.push_back(o);
      }
    }
  }
  const auto scalar = [&](const toml::node& n, std::string& label, std::string& cell) -> std::string {
    if (const auto* s = n.as_string()) {
      const std::string& text = s->get();
      if (p.unit.empty()) {
        label = folder_safe(text);
        cell = text;
      } else {
        std::string error;
        const auto si = parse_quantity(text, p.dimension, error);
        if (!si) fail(fmt::format("\"{}\": {} (parameter '{}' is shown in {})", text, error, p.name, p.unit));
        cell = shown_number(*si / p.unit_factor);
        label = cell + folder_safe(p.unit);
      }
      return toml_string(text);
    }
    if (const auto* i = n.as_integer()) {
      const auto value = i->get();
      cell = p.unit.empty() ? fmt::format("{}", value) : shown_number(static_cast<double>(value) / p.unit_factor);
      label = cell + folder_safe(p.unit);
      return fmt::format("{}", value);
    }
    if (const auto* f = n.as_floating_point()) {
      const double value = f->get();
      if (!std::isfinite(value)) fail(fmt::format("{} is not a finite number", value));
      cell = shown_number(value / p.unit_factor);
      label = cell + folder_safe(p.unit);
      std::string text = fmt::format("{:.17g}", value);
      if (text.find_first_of(".e") == std::string::npos) text += ".0";  // stays a TOML float
      return text;
    }
    if (const auto* b = n.as_boolean()) {
      label = cell = b->get() ? "true" : "false";
      return label;
    }
    owner.fail(key, element + "expected a number, a string, a boolean, an array of them, or a table "
                              "{ value = …, set = [...] }");
  };
  if (const toml::array* a = node->as_array()) {
    // An array-valued key (domain.hi): elements shown one by one.
    if (a->empty()) fail("an empty array is not a value");
    std::string text = "[";
    for (std::size_t k = 0; k < a->size(); ++k) {
      std::string label, cell;
      if (a->get(k)->is_array() || a->get(k)->is_table()) fail("an array value holds numbers, strings or booleans");
      text += (k ? ", " : "") + scalar(*a->get(k), label, cell);
      v.label += (k ? "x" : "") + label;
      v.cell += (k ? " " : "") + cell;
    }
    v.toml = text + "]";
  } else {
    if (node->is_table()) fail("a value table's `value` is a number, a string, a boolean or an array");
    v.toml = scalar(*node, v.label, v.cell);
  }
  return v;
}

/// Parameter names go into folder names (`name-value`, joined by `_`) and column names.
bool parameter_name_ok(const std::string& name) {
  return !name.empty() && std::isalpha(static_cast<unsigned char>(name.front())) &&
         std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)); });
}

SweepParameter read_parameter(Config& p, bool has_genesis) {
  SweepParameter sp;
  sp.name = p.string("name", std::nullopt);
  if (!parameter_name_ok(sp.name))
    p.fail("name", fmt::format("'{}': a parameter name is letters and digits, starting with a letter (it names "
                               "folders as name-value, joined by '_')",
                               sp.name));
  if (p.has("key") && p.has("keys")) p.fail("keys", "give `key` or `keys`, not both");
  if (p.has("keys")) {
    sp.keys = p.string_list("keys", {});
    if (sp.keys.empty()) p.fail("keys", "an empty list: give the scenario keys this parameter sets");
  } else if (p.has("key")) {
    sp.keys = {p.string("key", std::nullopt)};
  } else {
    p.fail("key", "missing required key (the scenario key the parameter sets, as --set names it, e.g. "
                  "\"stages.far-field.targets.x\"; or `keys` for several)");
  }
  for (const std::string& k : sp.keys)
    if (k.empty() || k.find('=') != std::string::npos || k.front() == '.' || k.back() == '.')
      p.fail(p.has("keys") ? "keys" : "key", fmt::format("'{}' is not a dotted scenario key", k));
  sp.unit = p.string("unit", "");
  if (!sp.unit.empty()) {
    const auto u = unit_of(sp.unit);
    if (!u) p.fail("unit", fmt::format("unknown unit '{}': give one of the units of scenario values (MPa, mm, …)", sp.unit));
    sp.dimension = u->first;
    sp.unit_factor = u->second;
  }
  const std::vector<std::string> applies = p.string_list("applies_to", {"control", "case"});
  if (applies.empty()) p.fail("applies_to", "an empty list: name the runs the overrides enter (genesis, control, case)");
  sp.genesis = sp.control = sp.case_run = false;
  for (const std::string& a : applies) {
    if (a == "genesis") {
      if (!has_genesis)
        p.fail("applies_to", "\"genesis\" needs a [genesis] table (the scenario whose specimen the cases start from)");
      sp.genesis = true;
    } else if (a == "control") {
      sp.control = true;
    } else if (a == "case") {
      sp.case_run = true;
    } else {
      p.fail("applies_to", fmt::format("\"{}\" is not one of \"genesis\", \"control\", \"case\"", a));
    }
  }
  p.finish();
  return sp;
}

/// `name-label` of the parameters a run takes, in parameter order, joined by `_`.
std::string run_name(const std::vector<SweepParameter>& parameters, const SweepCase& c,
                     bool (*takes)(const SweepParameter&)) {
  std::string name;
  for (std::size_t k = 0; k < parameters.size(); ++k)
    if (c.values[k] && takes(parameters[k]))
      name += (name.empty() ? "" : "_") + parameters[k].name + "-" + c.values[k]->label;
  return name.empty() ? "base" : name;
}

void add_values(std::vector<std::string>& overrides, const std::vector<SweepParameter>& parameters, const SweepCase& c,
                bool (*takes)(const SweepParameter&)) {
  for (std::size_t k = 0; k < parameters.size(); ++k) {
    if (!c.values[k] || !takes(parameters[k])) continue;
    for (const std::string& key : parameters[k].keys) overrides.push_back(key + "=" + c.values[k]->toml);
    overrides.insert(overrides.end(), c.values[k]->extra.begin(), c.values[k]->extra.end());
  }
}

bool enters_genesis(const SweepParameter& p) { return p.genesis; }
// A control run starts from the genesis' specimen, so the genesis' values name it too.
bool enters_control(const SweepParameter& p) { return p.genesis || p.control; }
bool takes_control(const SweepParameter& p) { return p.control; }
bool enters_case(const SweepParameter&) { return true; }
bool takes_case(const SweepParameter& p) { return p.case_run; }

/// What a run's name stands for: the labels and the overrides that go with them (a value's `set`).
std::string run_signature(const std::vector<SweepParameter>& parameters, const SweepCase& c,
                          bool (*takes)(const SweepParameter&)) {
  std::string sig;
  for (std::size_t k = 0; k < parameters.size(); ++k)
    if (c.values[k] && takes(parameters[k])) {
      sig += parameters[k].name + "-" + c.values[k]->label + "{";
      for (const std::string& o : c.values[k]->extra) sig += o + ";";
      sig += "}";
    }
  return sig;
}

/// The run named `run.name` among `runs` (one per distinct name), added when new. Values that
/// print alike are one value ("60 MPa" and 6e7); two cases that reach one name with different
/// `set`s of a value table would share a folder they disagree on: refused.
std::size_t shared_run(std::vector<SweepRun>& runs, std::map<std::string, std::pair<std::size_t, std::string>>& by_name,
                       SweepRun run, const std::string& signature, const std::filesystem::path& file) {
  const auto it = by_name.find(run.name);
  if (it == by_name.end()) {
    by_name.emplace(run.name, std::pair{runs.size(), signature});
    runs.push_back(std::move(run));
    return runs.size() - 1;
  }
  if (it->second.second != signature)
    throw InputError(fmt::format("{}: two {} runs would share the folder '{}' with different overrides (the `set` of "
                                 "a value table differs between cases whose values print alike); give them values "
                                 "that differ",
                                 file.string(), sweep_run_kind_name(run.kind), run.name));
  return it->second.first;
}

}  // namespace

SweepPlan plan_sweep(const std::filesystem::path& file, const std::filesystem::path& out) {
  toml::table table = parse_toml_file(file);
  Config root(table, "", std::make_shared<const std::string>(file.string()));
  SweepPlan plan;
  plan.file = file;
  std::error_code ec;
  plan.out = std::filesystem::absolute(out, ec).lexically_normal();
  if (ec) throw InputError(fmt::format("--out '{}': cannot resolve the path: {}", out.string(), ec.message()));

  plan.base = root.input_path("base", std::nullopt);
  if (!std::filesystem::is_regular_file(plan.base, ec))
    root.fail("base", fmt::format("no scenario file '{}' (paths are relative to the sweep file's folder)",
                                  plan.base.string()));
  plan.breakout_stage = root.string("breakout_stage", "breakout");
  if (plan.breakout_stage.empty()) root.fail("breakout_stage", "must name the stage that takes `control`");
  // Every run checkpoints, so that an interrupted or killed run resumes near where it stopped.
  const std::int64_t checkpoint_interval = root.integer("checkpoint_interval", 10000, 0);
  const std::vector<std::string> common = root.string_list("set", {});
  check_overrides(root, "set", common);
  std::vector<std::int64_t> seeds;
  if (root.has("seeds")) {
    seeds = root.integer_list("seeds", 0);
    for (std::size_t k = 1; k < seeds.size(); ++k)
      if (std::find(seeds.begin(), seeds.begin() + static_cast<std::ptrdiff_t>(k), seeds[k]) !=
          seeds.begin() + static_cast<std::ptrdiff_t>(k))
        root.fail("seeds", fmt::format("seed {} is listed twice", seeds[k]));
  }

  std::vector<std::string> genesis_set;
  if (root.has("genesis")) {
    Config g = root.table("genesis");
    plan.genesis = g.input_path("base", std::nullopt);
    if (!std::filesystem::is_regular_file(*plan.genesis, ec))
      g.fail("base", fmt::format("no scenario file '{}' (paths are relative to the sweep file's folder)",
                                 plan.genesis->string()));
    plan.genesis_file = g.output_name("file", "specimen.ckpt");
    genesis_set = g.string_list("set", {});
    check_overrides(g, "set", genesis_set);
    g.finish();
  }
  std::vector<std::string> control_set;
  if (root.has("control")) {
    Config c = root.table("control");
    if (!c.has("set"))
      c.fail("set", "missing required key (the overrides that make a case its control run: crushing and bond "
                    "failure off, docs/model.md §9 step 2)");
    control_set = c.string_list("set", {});
    if (control_set.empty()) c.fail("set", "an empty list: a control run is the case with crushing and bond failure off");
    check_overrides(c, "set", control_set);
    c.finish();
    plan.controls = true;
  }

  std::set<std::string> names;
  for (Config p : root.array_of_tables("parameters")) {
    SweepParameter sp = read_parameter(p, plan.genesis.has_value());
    if (!names.insert(sp.name).second) p.fail("name", fmt::format("'{}' names another parameter too", sp.name));
    if (sp.name == "seed" && !seeds.empty())
      p.fail("name", "'seed' is the parameter of the top-level `seeds`; give the seeds there or here, not both");
    plan.parameters.push_back(std::move(sp));
  }
  const std::size_t own = plan.parameters.size();
  if (!seeds.empty()) {
    // The seed draws the packing, the bonds and the strengths: a seed's genesis, control and case.
    SweepParameter seed;
    seed.name = "seed";
    seed.keys = {"seed"};
    seed.genesis = plan.genesis.has_value();
    plan.parameters.push_back(std::move(seed));
  }

  const auto refuse_seed = [&](Config& c) {
    if (!seeds.empty() && c.node("seed"))
      c.fail("seed", "the top-level `seeds` gives every case its seeds; remove it here or there");
  };
  std::vector<SweepCase> cases;
  for (Config c : root.array_of_tables("cases")) {
    SweepCase sc;
    sc.values.resize(plan.parameters.size());
    for (std::size_t k = 0; k < own; ++k)
      if (const toml::node* n = c.node(plan.parameters[k].name))
        sc.values[k] = read_value(c, plan.parameters[k].name, *n, plan.parameters[k], "");
    refuse_seed(c);
    c.finish();
    cases.push_back(std::move(sc));
  }
  std::vector<Config> grids;
  if (const toml::node* g = table.get("grid"); g && g->is_array())
    grids = root.array_of_tables("grid");
  else if (g)
    grids.push_back(root.table("grid"));
  for (std::size_t gi = 0; gi < grids.size(); ++gi) {
    Config& g = grids[gi];
    std::vector<std::vector<SweepValue>> axes(plan.parameters.size());
    bool any = false;
    for (std::size_t k = 0; k < own; ++k) {
      toml::node* n = g.node(plan.parameters[k].name);
      if (!n) continue;
      const toml::array* a = n->as_array();
      const std::string& name = plan.parameters[k].name;
      if (!a) g.fail(name, "expected an array of values (the grid takes every combination of them)");
      if (a->empty()) g.fail(name, "an empty list: a grid takes at least one value of each parameter it names");
      for (std::size_t e = 0; e < a->size(); ++e)
        axes[k].push_back(read_value(g, name, *a->get(e), plan.parameters[k], fmt::format("element {}: ", e)));
      any = true;
    }
    refuse_seed(g);
    g.finish();
    if (!any)
      root.fail("grid", fmt::format("{}names no parameter: give each swept parameter a list of values",
                                    grids.size() > 1 ? fmt::format("element {} ", gi) : ""));
    // Every combination, the first parameter varying slowest.
    std::vector<std::size_t> swept;
    for (std::size_t k = 0; k < own; ++k)
      if (!axes[k].empty()) swept.push_back(k);
    std::vector<std::size_t> at(swept.size(), 0);
    for (std::size_t j = swept.size(); j > 0;) {
      SweepCase sc;
      sc.values.resize(plan.parameters.size());
      for (std::size_t i = 0; i < swept.size(); ++i) sc.values[swept[i]] = axes[swept[i]][at[i]];
      cases.push_back(std::move(sc));
      for (j = swept.size(); j > 0 && ++at[j - 1] == axes[swept[j - 1]].size(); --j) at[j - 1] = 0;
    }
  }
  if (cases.empty())
    throw InputError(fmt::format("{}: no cases: give [[cases]] tables or a [grid] of parameter values",
                                 file.string()));
  root.finish();

  // Every case on every seed, the seed varying fastest.
  if (!seeds.empty()) {
    std::vector<SweepCase> seeded;
    for (const SweepCase& c : cases)
      for (const std::int64_t s : seeds) {
        SweepCase sc = c;
        const std::string text = std::to_string(s);
        sc.values.back() = SweepValue{text, text, text, {}};
        seeded.push_back(std::move(sc));
      }
    cases = std::move(seeded);
  }

  std::vector<std::string> first;
  if (checkpoint_interval > 0) first.push_back(fmt::format("output.checkpoint_interval={}", checkpoint_interval));
  std::vector<SweepRun> genesis_runs, control_runs, case_runs;
  std::map<std::string, std::pair<std::size_t, std::string>> genesis_names, control_names, case_names;
  std::vector<std::size_t> case_genesis, case_control;
  for (const SweepCase& c : cases) {
    const std::size_t index = plan.cases.size();
    SweepRun cr;
    cr.kind = SweepRunKind::case_run;
    cr.name = run_name(plan.parameters, c, enters_case);
    cr.dir = plan.out / "cases" / cr.name;
    cr.scenario = plan.base;
    cr.case_index = index;
    const std::string signature = run_signature(plan.parameters, c, enters_case);
    if (const auto seen = case_names.find(cr.name); seen != case_names.end()) {
      if (seen->second.second != signature)
        throw InputError(fmt::format("{}: two cases would share the folder '{}' with different overrides (the `set` "
                                     "of a value table differs between values that print alike); give them values "
                                     "that differ",
                                     file.string(), cr.name));
      continue;  // the same values again: the same case
    }

    std::vector<std::string> start = first;
    std::optional<std::size_t> genesis;
    if (plan.genesis) {
      SweepRun gr;
      gr.kind = SweepRunKind::genesis;
      gr.name = run_name(plan.parameters, c, enters_genesis);
      gr.dir = plan.out / "genesis" / gr.name;
      gr.scenario = *plan.genesis;
      gr.case_index = index;
      gr.overrides = first;
      gr.overrides.insert(gr.overrides.end(), genesis_set.begin(), genesis_set.end());
      add_values(gr.overrides, plan.parameters, c, enters_genesis);
      // A case then starts from the genesis' saved specimen (docs/user-guide.md, `specimen`).
      start.push_back("specimen=" + (gr.dir / plan.genesis_file).string());
      genesis = shared_run(genesis_runs, genesis_names, std::move(gr),
                           run_signature(plan.parameters, c, enters_genesis), file);
    }
    std::optional<std::size_t> control;
    if (plan.controls) {
      SweepRun ctl;
      ctl.kind = SweepRunKind::control;
      ctl.name = run_name(plan.parameters, c, enters_control);
      ctl.dir = plan.out / "controls" / ctl.name;
      ctl.scenario = plan.base;
      ctl.case_index = index;
      ctl.overrides = start;
      ctl.overrides.insert(ctl.overrides.end(), common.begin(), common.end());
      add_values(ctl.overrides, plan.parameters, c, takes_control);
      ctl.overrides.insert(ctl.overrides.end(), control_set.begin(), control_set.end());
      control = shared_run(control_runs, control_names, std::move(ctl),
                           run_signature(plan.parameters, c, enters_control), file);
    }
    cr.overrides = start;
    cr.overrides.insert(cr.overrides.end(), common.begin(), common.end());
    add_values(cr.overrides, plan.parameters, c, takes_case);
    // §9 step 2: the band threshold from the control run's largest compaction in the window.
    if (control)
      cr.overrides.push_back(fmt::format("stages.{}.control={}", plan.breakout_stage,
                                         control_runs[*control].dir.string()));
    case_genesis.push_back(genesis.value_or(SIZE_MAX));
    case_control.push_back(control.value_or(SIZE_MAX));
    case_names.emplace(cr.name, std::pair{case_runs.size(), signature});
    case_runs.push_back(std::move(cr));
    plan.cases.push_back(c);
  }
  const std::size_t n_genesis = genesis_runs.size();
  plan.runs = std::move(genesis_runs);
  for (SweepRun& r : control_runs) {
    if (case_genesis[r.case_index] != SIZE_MAX) r.needs = {case_genesis[r.case_index]};
    plan.runs.push_back(std::move(r));
  }
  for (std::size_t k = 0; k < case_runs.size(); ++k) {
    SweepRun& r = case_runs[k];
    if (case_genesis[k] != SIZE_MAX) r.needs.push_back(case_genesis[k]);
    if (case_control[k] != SIZE_MAX) r.needs.push_back(n_genesis + case_control[k]);
    plan.case_runs.push_back(plan.runs.size());
    plan.runs.push_back(std::move(r));
  }
  return plan;
}

}  // namespace dembreak
