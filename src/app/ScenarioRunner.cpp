// The scenario runner (app/Scenario.h): the stages in order, with checkpoints, resume and
// interrupts; summary.json and the logs are written by app/RunSummary.cpp.
#include "app/Scenario.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "app/RunSummary.h"
#include "checkpoint/Checkpoint.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/RunFiles.h"
#include "measure/InertialNumber.h"
#include "stage/HistoryWriter.h"
#include "stage/Interrupt.h"
#include "stage/Progress.h"

namespace dembreak {

namespace {

std::string stage_signature(const Scenario& sc) {
  std::string sig;
  for (const auto& st : sc.stages) sig += st->type() + ":" + st->name + ";";
  return sig;
}

/// What a resume must share with the run that wrote its checkpoint: the resolved scenario but its
/// [output] table and the vtk stages' encoding (intervals and file settings may change between
/// the two). For a checkpoint of an older format, the defaults that format's dembreak did not yet
/// write are left out: before format 7, `material.contact_law` (the linear law was the only one).
std::string resume_identity(const toml::table& resolved, std::uint32_t written_format = checkpoint_format_version) {
  toml::table t = resolved;
  t.erase("output");
  // A resumed run's state is the checkpoint's; the specimen it began from is not read again, and
  // its path is spelt as resolved (absolute since relative paths follow the scenario file).
  t.erase("specimen");
  // How a vtk stage encodes its files changes no result, as the [output] keys do not (and
  // dembreaks before these keys wrote none).
  if (auto* stages = t["stages"].as_array())
    for (auto& stage : *stages)
      if (auto* table = stage.as_table(); table && table->get_as<std::string>("type") &&
                                          **table->get_as<std::string>("type") == "vtk")
        for (const char* key : {"format", "compress", "contacts"}) table->erase(key);
  if (written_format < 7)
    if (auto* material = t["material"].as_table())
      if (material->get_as<std::string>("contact_law") && **material->get_as<std::string>("contact_law") == "linear")
        material->erase("contact_law");
  std::ostringstream text;
  text << t;
  return text.str();
}

/// Refuses a resume whose resolved scenario differs from the writer's, quoting the first
/// differing line of each.
void check_same_scenario(const std::filesystem::path& checkpoint, const std::string& written, const std::string& now) {
  if (written.empty() || written == now) return;
  std::istringstream a(written), b(now);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(a, la)), gb = static_cast<bool>(std::getline(b, lb));
    if (!ga) la = "(nothing)";
    if (!gb) lb = "(nothing)";
    if (la != lb || (!ga && !gb)) break;
  }
  throw InputError(fmt::format("--resume {}: the checkpoint was written under another scenario (there `{}`, here `{}`); "
                               "resume with the same file and the same --set overrides (only [output] keys may "
                               "differ)",
                               checkpoint.string(), la, lb));
}

}  // namespace

std::string resolved_scenario_text(const Scenario& sc) {
  std::ostringstream resolved;
  resolved << "# resolved scenario: every default filled in (defaults in SI units, given values as written)\n"
           << sc.table << '\n';
  return resolved.str();
}

nlohmann::json run_scenario(Scenario& sc, const RunOptions& options) {
  std::filesystem::create_directories(options.out_dir);
  write_file_atomically(options.out_dir / "scenario.resolved.toml", resolved_scenario_text(sc));
  print_input_warnings(sc);
  Simulation& sim = sc.prototype;
  Random rng(sc.seed);
  HistoryWriter history(options.out_dir / "history.csv", sim);
  Progress progress(options.progress);
  nlohmann::json stages = nlohmann::json::array();
  const std::string signature = stage_signature(sc);
  const std::string identity = resume_identity(sc.table);
  RunPosition resume_at;
  if (!options.resume.empty()) {
    read_checkpoint(options.resume, sim, resume_at);
    if (resume_at.stage_signature != signature)
      throw InputError(fmt::format("--resume {}: the checkpoint was written by a scenario with stages [{}], this one "
                                   "has [{}]; resume with the scenario that wrote it",
                                   options.resume.string(), resume_at.stage_signature, signature));
    if (resume_at.next_stage >= sc.stages.size())
      throw InputError(fmt::format("--resume {}: the checkpoint's next stage is {} of {}: a finished run has nothing "
                                   "to resume",
                                   options.resume.string(), resume_at.next_stage, sc.stages.size()));
    check_same_scenario(options.resume, resume_at.resolved_scenario,
                        resume_identity(sc.table, resume_at.format_version));
    std::istringstream(resume_at.rng_state) >> rng.engine();
    stages = nlohmann::json::parse(resume_at.reports_json);
    history.restore(resume_at.history_csv);
  }
  // Collections continue from the checkpoint's time (VtkCollections).
  VtkCollections collections(options.resume.empty() ? std::nullopt : std::optional<double>(sim.time));
  install_interrupt_handlers();
  // Wall-clock seconds per stage go to timing.json, apart from the reproducible outputs.
  nlohmann::json timing = nlohmann::json::array();
  for (std::size_t k = resume_at.next_stage; k < sc.stages.size(); ++k) {
    Stage& stage = *sc.stages[k];
    // Continued when it has cycled or kept progress; begun afresh otherwise.
    const bool resumed = !options.resume.empty() && k == resume_at.next_stage &&
                         (resume_at.stage_cycles > 0 || !resume_at.stage_state.empty());
    if (!resumed) {
      sim.stage_names.push_back(stage.name);
      sim.stage_index = static_cast<std::uint32_t>(sim.stage_names.size() - 1);
    }
    StageContext ctx{sim, rng, history, progress, stage.name, k, sc.stages.size(), sc.history_interval,
                     options.out_dir, 0, {}, 0.0, {}, resumed, sc.checkpoint_interval, sc.keep_checkpoints, {},
                     &collections, sc.vtk_interval, {}};
    ctx.write_vtk_frame = [&](const Simulation& model) {
      (void)write_vtk_state(model, options.out_dir, sc.vtk_frames, vtk_frame_prefix(model.step), collections);
    };
    if (resumed) {
      ctx.stage_cycles = resume_at.stage_cycles;
      ctx.stage_state = resume_at.stage_state;
      ctx.max_inertial_number = resume_at.max_inertial_number;
    }
    // Steps of this stage so far, counting those before a resume.
    const std::uint64_t step0 = sim.step - (resumed ? resume_at.stage_cycles : 0);
    ctx.save_checkpoint = [&](const std::filesystem::path& path, const nlohmann::json* finished) {
      RunPosition pos;
      pos.stage_signature = signature;
      pos.resolved_scenario = identity;
      std::ostringstream engine_state;
      engine_state << rng.engine();
      pos.rng_state = engine_state.str();
      nlohmann::json reports = stages;
      if (finished) {
        nlohmann::json r = *finished;
        r["name"] = stage.name;
        r["type"] = stage.type();
        r["steps"] = sim.step - step0;
        if (sim.step > step0) r["inertial_number_max"] = ctx.max_inertial_number;
        reports.push_back(std::move(r));
        pos.next_stage = k + 1;
      } else {
        pos.next_stage = k;
        pos.stage_cycles = ctx.stage_cycles;
        pos.stage_state = ctx.stage_state;
        pos.max_inertial_number = ctx.max_inertial_number;
      }
      pos.reports_json = reports.dump();
      pos.history_csv = history.text();
      write_checkpoint(path, sim, pos);
      history.flush_partial();
    };
    nlohmann::json report;
    const auto wall_clock_start = std::chrono::steady_clock::now();
    try {
      report = stage.run(ctx);
    } catch (const SimulationError& e) {
      const std::filesystem::path kept = options.out_dir / run_files::failed_checkpoint;
      ctx.save_checkpoint(kept, nullptr);
      throw SimulationError(fmt::format("{} (state kept in {})", e.what(), kept.string()));
    } catch (const InputError&) {
      history.flush_partial();
      throw;
    }
    report["name"] = stage.name;
    report["type"] = stage.type();
    report["steps"] = sim.step - step0;
    if (sim.step > step0) {
      report["inertial_number_max"] = ctx.max_inertial_number;
      if (ctx.max_inertial_number > quasi_static_inertial_number) {
        const std::string warning = fmt::format(
            "inertial number {:.3g} > {:g}: not quasi-static for part of the stage (docs/model.md §3.5); the "
            "walls moved too fast for the grains: slow the loading (servo max_step_fraction, ramp_cycles)",
            ctx.max_inertial_number, quasi_static_inertial_number);
        report["warnings"].push_back(warning);
        std::fprintf(stderr, "dembreak: warning: stage '%s': %s\n", stage.name.c_str(), warning.c_str());
      }
    }
    timing.push_back({{"name", stage.name},
                      {"type", stage.type()},
                      {"cycles", sim.step - step0},
                      {"particles", sim.particles.size()},
                      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_clock_start).count()}});
    write_file_atomically(options.out_dir / "timing.json", timing.dump(2) + "\n");
    stages.push_back(std::move(report));
    // After every stage, so that a later `figure` stage plots the specimen as it is then.
    write_size_curve(options.out_dir / run_files::size_curve, sim, stages);
  }
  history.commit();
  return write_run_summary(sc, options.out_dir, stages);
}

}  // namespace dembreak
