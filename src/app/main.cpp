// dembreak command line: run a scenario or a sweep of them, benchmark the engine.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string_view>
#include <algorithm>
#include <iostream>
#include <thread>

#include "Version.h"
#include "app/Analytic.h"
#include "app/Bench.h"
#include "app/Calibration.h"
#include "app/ParameterReference.h"
#include "app/Scenario.h"
#include "app/Sweep.h"
#include "core/Error.h"
#include "io/RunFiles.h"
#include "sweep/SweepPlan.h"

#ifdef _OPENMP
#include <omp.h>
#endif

using namespace dembreak;

namespace {
/// At most 4 threads per hardware thread: more only slows a run, and libgomp fails on absurd counts.
int thread_limit() { return 4 * static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

/// A whole number ≥ `min` given on the command line, with a message that says so (CLI11's own
/// numeric checks quote the largest double as the upper bound).
CLI::Validator whole_number(long long min) {
  return CLI::Validator(
      [min](std::string& text) -> std::string {
        std::size_t used = 0;
        long long value = 0;
        try {
          value = std::stoll(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || value < min)
          return fmt::format("'{}' is not a whole number {}", text, min == 0 ? "≥ 0 (0 = all cores)" : "≥ 1");
        return {};
      },
      min == 0 ? "INT≥0" : "INT≥1");
}

void set_threads(int threads) {
  if (threads > thread_limit())
    throw InputError(fmt::format("--threads {}: this machine has {} hardware threads; use at most {}", threads,
                                 std::max(1u, std::thread::hardware_concurrency()), thread_limit()));
#ifdef _OPENMP
  if (threads > 0) omp_set_num_threads(threads);
#else
  (void)threads;
#endif
}

/// A new run into a folder that holds an earlier run's outputs would mix the two (a failed run
/// would leave the old summary.json beside its own partial files): refused unless --overwrite,
/// which removes them first, and the earlier run's checkpoints with them (a numbered checkpoint
/// past this run's end, or an interrupted.ckpt, would otherwise pass for this run's own and be
/// resumed). --resume continues its own folder.
void clear_earlier_run(const std::filesystem::path& out, bool overwrite) {
  std::error_code ec;
  if (out.empty()) throw InputError("--out '': an output folder is needed");
  if (std::filesystem::exists(out, ec) && !std::filesystem::is_directory(out, ec))
    throw InputError(fmt::format("--out '{}' is a file, not a folder", out.string()));
  for (auto up = out.parent_path(); !up.empty() && up != up.root_path(); up = up.parent_path())
    if (std::filesystem::exists(up, ec) && !std::filesystem::is_directory(up, ec))
      throw InputError(fmt::format("--out '{}': '{}' is a file, not a folder", out.string(), up.string()));
  std::vector<std::string> found;
  for (const std::string_view name : run_files::outputs)
    if (std::filesystem::exists(out / name, ec)) found.emplace_back(name);
  if (found.empty()) return;
  if (!overwrite)
    throw InputError(fmt::format("--out '{}' holds the outputs of an earlier run ({}); give --overwrite to replace "
                                 "them, --resume CHECKPOINT to continue it, or another --out",
                                 out.string(), fmt::join(found, ", ")));
  for (const std::string& name : found) std::filesystem::remove(out / name, ec);
  std::vector<std::filesystem::path> stale;
  for (const auto& entry : std::filesystem::directory_iterator(out, ec))
    if (entry.is_regular_file(ec) && run_files::is_checkpoint(entry.path().filename().string()))
      stale.push_back(entry.path());
  for (const auto& file : stale) std::filesystem::remove(file, ec);
}

void print_summary(const nlohmann::json& s) {
  std::printf("particles %s, contacts %s, steps %s, simulated time %.4g s, R_unb %.3g\n", s["particles"].dump().c_str(),
              s["contacts"].dump().c_str(), s["steps"].dump().c_str(), s["time_s"].get<double>(),
              s["unbalanced_ratio"].get<double>());
  for (const auto& [name, w] : s["walls"].items())
    std::printf("  wall %-6s stress %10.4f MPa  contacts %s\n", name.c_str(), w["stress_Pa"].get<double>() / 1e6,
                w["contacts"].dump().c_str());
}
}  // namespace

int main(int argc, char** argv) {
  // libgomp reads its wait policy when it loads, before main. Its default spins ~300k times
  // at every barrier, which on a loaded 2-core machine (CI runs tests side by side) made small
  // runs 30× slower. Unless the user chose a policy, restart once with a short spin.
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT") && !std::getenv("DEMBREAK_NO_REEXEC")) {
    setenv("GOMP_SPINCOUNT", "2000", 1);
    setenv("DEMBREAK_NO_REEXEC", "1", 1);
    execv("/proc/self/exe", argv);  // returns only on failure; then go on with the default
  }
  CLI::App app{"dembreak: discrete element engine for bonded rock"};
  app.set_version_flag("--version", fmt::format("dembreak {} (git {}, {} build, {}; flags: {})", build::version,
                                                 build::git_revision, build::build_type, build::compiler, build::flags));
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "run a TOML scenario");
  std::string scenario_file, out_dir = "out";
  std::vector<std::string> overrides;
  int threads = 0;
  bool quiet = false;
  run->add_option("scenario", scenario_file, "scenario file (TOML)")->required();
  run->add_option("--out", out_dir, "output folder")->capture_default_str();
  run->add_option("--set", overrides, "override a scenario value: dotted.key=value (repeatable)");
  run->add_option("--threads", threads, "OpenMP threads (0 = all cores)")->check(whole_number(0));
  run->add_flag("--quiet", quiet, "no progress line");
  bool overwrite = false;
  run->add_flag("--overwrite", overwrite, "replace the outputs of an earlier run in --out (refused otherwise)");
  std::string resume;
  run->add_option("--resume", resume, "continue this scenario from a checkpoint it wrote (save stage, "
                                      "checkpoint_interval, or SIGINT/SIGTERM)");

  auto* validate = app.add_subcommand(
      "validate", "parse a scenario and make every check that needs no cycling (keys, ranges, units, the hole "
                  "against the specimen), without running it");
  std::string validate_file;
  std::vector<std::string> validate_overrides;
  validate->add_option("scenario", validate_file, "scenario file (TOML)")->required();
  validate->add_option("--set", validate_overrides, "override a scenario value: dotted.key=value (repeatable)");
  bool print_resolved = false;
  validate->add_flag("--resolved", print_resolved,
                     "print the resolved scenario (every default filled in, overrides applied) instead of a summary");

  auto* describe = app.add_subcommand(
      "describe-parameters", "print the described scenario parameters (key, unit, default, allowed and plausible "
                             "ranges, meaning) as the markdown table of docs/user-guide.md");

  auto* bench = app.add_subcommand("bench", "measure particle-steps per second");
  BenchOptions bo;
  bool bench_json = false;
  std::string packing;
  bench->add_option("--particles", bo.particles, "particles in the dense packing")->capture_default_str();
  bench->add_option("--steps", bo.steps, "timed steps")->capture_default_str();
  bench->add_option("--warmup", bo.warmup, "untimed steps before timing")->capture_default_str();
  bench->add_option("--threads", bo.threads, "OpenMP threads (0 = all cores)")->check(whole_number(0));
  bench->add_option("--seed", bo.seed, "seed of the packing")->capture_default_str();
  bench->add_option("--packing", packing, "packing file '# Lx Ly Lz N' + 'x y z r' (periodic, peers' setup)");
  std::string dense_packing;
  bench->add_option("--dense-packing", dense_packing,
                    "checkpoint of the dense packing: read if FILE exists (written for the same --particles and "
                    "--seed), else built and written there, so that repeated runs skip the construction")
      ->excludes("--packing");
  bench->add_option("--bonded-fraction", bo.bonded_fraction, "fraction of contacts bonded (Table 1 cement)")
      ->check(CLI::Range(0.0, 1.0));
  bench->add_flag("--crushing", bo.crushing, "run the grain-crushing test every step (strengths too high to crush)");
  bench->add_flag("--production", bo.production,
                  "the base case's mix: 30 % bonded (Table 1 cement), μ = 1.5, six servo walls, crushing on with "
                  "2 % of the grains crushing and recovering in the window");
  bench->add_flag("--json", bench_json, "print one JSON object");
  std::string write_packing_path;
  bench->add_option("--write-packing", write_packing_path,
                    "build the peers' periodic packing of --particles balls (--seed) and write it as FILE, FILE.lammps "
                    "(LAMMPS/LIGGGHTS data) and FILE.contacts; time nothing")
      ->excludes("--packing")
      ->excludes("--dense-packing");
  add_analytic_command(app);

  auto* calibrate = app.add_subcommand(
      "calibrate", "iterate a triaxial scenario until its macro-properties meet the targets of a calibration file");
  CalibrationOptions co;
  std::string calibration_file, calibration_out = "calibration";
  int calibration_threads = 0;
  calibrate->add_option("file", calibration_file, "calibration file (TOML)")->required();
  calibrate->add_option("--out", calibration_out, "output folder (iteration_<k>/, calibration.csv, calibrated.toml)")
      ->capture_default_str();
  calibrate->add_option("--threads", calibration_threads, "OpenMP threads (0 = all cores)")
      ->check(whole_number(0));
  calibrate->add_flag("--quiet", co.quiet, "no progress or per-iteration lines");
  calibrate->add_option("--set", co.overrides, "override a value of the base scenario in every iteration (repeatable)");

  auto* sweep = app.add_subcommand(
      "sweep", "run a family of breakout cases from a sweep file, each against its own control run, up to N at a "
               "time, resumable; then tabulate (sweep.csv) and plot them");
  SweepOptions so;
  sweep->add_option("file", so.file, "sweep file (TOML)")->required();
  sweep->add_option("--out", so.out, "output folder (default: out/<the sweep file's name>)");
  sweep->add_option("--jobs", so.jobs, "runs at a time (default: hardware threads / threads per job)")
      ->check(whole_number(1));
  sweep->add_option("--threads-per-job", so.threads_per_job, "OpenMP threads of each run")
      ->check(whole_number(1))
      ->capture_default_str();
  sweep->add_flag("--quiet", so.quiet, "no progress line (failures are still reported)");
  auto* print_commands = sweep->add_flag(
      "--print-commands", so.print_commands,
      "print the command of every run, one a line, in dependency order (genesis, controls, cases), and run none");
  sweep->add_option("--phase", so.phase, "with --print-commands: only the genesis, controls or cases commands")
      ->check(CLI::IsMember({"genesis", "controls", "cases"}))
      ->needs(print_commands);
  sweep->add_flag("--collect", so.collect, "run nothing: tabulate the finished cases into sweep.csv and plot them")
      ->excludes(print_commands);
  bool no_figures = false;
  sweep->add_flag("--no-figures", no_figures, "write sweep.csv only, no figures");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version end here with exit 0; a command line that cannot be read is bad input
    // like any other: exit 2 with the message (docs/user-guide.md).
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "dembreak: error: %s\nRun with --help for more information.\n", e.what());
    return 2;
  }

  try {
    if (*describe) {
      std::fputs(scenario_parameters_markdown().c_str(), stdout);
      return 0;
    }
    if (*validate) {
      const Scenario sc = load_scenario(validate_file, validate_overrides);
      print_input_warnings(sc);
      if (print_resolved) {
        std::cout << sc.table << '\n';
        return 0;
      }
      std::string names;
      for (const auto& st : sc.stages) names += (names.empty() ? "" : ", ") + st->name;
      std::printf("%s: valid; %zu stages: %s\n", validate_file.c_str(), sc.stages.size(), names.c_str());
      return 0;
    }
    if (*run) {
      set_threads(threads);
      Scenario sc = load_scenario(scenario_file, overrides);
      if (resume.empty()) clear_earlier_run(out_dir, overwrite);
      RunOptions ro;
      ro.out_dir = out_dir;
      ro.progress = !quiet && isatty(STDERR_FILENO);
      ro.resume = resume;
      try {
        const nlohmann::json summary = run_scenario(sc, ro);
        if (!quiet) print_summary(summary);
      } catch (const RunInterrupted& stop) {
        // The same overrides and thread count: a resume checks the scenario, and the thread
        // count is part of what makes a run bit-identical.
        std::string again = fmt::format("dembreak run {} --out {}", shell_quote(scenario_file), shell_quote(out_dir));
        for (const std::string& o : overrides) again += " --set " + shell_quote(o);
        if (threads > 0) again += fmt::format(" --threads {}", threads);
        again += " --resume " + shell_quote(stop.checkpoint);
        std::fprintf(stderr, "\ndembreak: stopped by signal %d; checkpoint written to %s\n  continue with: %s\n",
                     stop.signal, stop.checkpoint.c_str(), again.c_str());
        return 128 + stop.signal;
      }
      return 0;
    }
    if (*sweep) {
      if (so.threads_per_job > thread_limit())
        throw InputError(fmt::format("--threads-per-job {}: this machine has {} hardware threads; use at most {}",
                                     so.threads_per_job, std::max(1u, std::thread::hardware_concurrency()),
                                     thread_limit()));
      so.figures = !no_figures;
      return run_sweep(so);
    }
    if (*calibrate) {
      set_threads(calibration_threads);
      co.file = calibration_file;
      co.out_dir = calibration_out;
      try {
        return run_calibration(co);
      } catch (const RunInterrupted& stop) {
        std::fprintf(stderr, "\ndembreak: calibration stopped by signal %d; run the same command again to continue "
                             "from the last finished iteration\n", stop.signal);
        return 128 + stop.signal;
      }
    }
    if (*bench) {
      set_threads(bo.threads);
      if (!packing.empty()) bo.packing = packing;
      if (!dense_packing.empty()) bo.dense_packing = dense_packing;
      if (bo.particles < 2) throw InputError("--particles must be at least 2");
      if (!write_packing_path.empty()) {
        const nlohmann::json w = write_peer_packing(bo, write_packing_path);
        if (bench_json)
          std::cout << w.dump() << '\n';
        else
          std::cout << fmt::format(
              "wrote {} ({} balls, cell {:.6g} m, solid fraction {:.4f}, Z {:.2f}, mean stress {:.3g} MPa), {} and {} "
              "in {:.1f} s\n",
              w["packing"].get<std::string>(), w["particles"].get<std::size_t>(), w["cell_length_m"].get<double>(),
              w["solid_fraction"].get<double>(), w["contacts_per_particle"].get<double>(),
              w["mean_stress_Pa"].get<double>() / 1e6, w["lammps_data"].get<std::string>(),
              w["overlapping_pairs_file"].get<std::string>(), w["seconds"].get<double>());
        return 0;
      }
      const nlohmann::json r = run_benchmark(bo);
      if (bench_json) {
        std::cout << r.dump() << '\n';
      } else {
        std::cout << fmt::format(
            "particles {}  contacts {:.0f} (Z {:.2f})  steps {}  threads {}  {:.3f} s\n"
            "particle-steps/s {:.3e}  contact-steps/s {:.3e}  ({:.1f} ns per contact-step per thread, {} rebuilds)\n",
            r["particles"].get<std::size_t>(), r["contacts"].get<double>(), r["contacts_per_particle"].get<double>(),
            r["steps"].get<std::uint64_t>(), r["threads"].get<int>(), r["seconds"].get<double>(),
            r["particle_steps_per_s"].get<double>(), r["contact_steps_per_s"].get<double>(),
            r["ns_per_contact_step_per_thread"].get<double>(), r["neighbor_rebuilds"].get<std::uint64_t>());
        std::cout << fmt::format("memory: {:.0f} MB resident ({:.0f} bytes per particle), peak {:.0f} MB\n",
                                 r["resident_bytes"].get<double>() / 1e6, r["resident_bytes_per_particle"].get<double>(),
                                 r["peak_resident_bytes"].get<double>() / 1e6);
        std::cout << "profile (s):";
        for (const auto& [phase, sec] : r["profile_seconds"].items())
          std::cout << fmt::format(" {} {:.3f}", phase, sec.get<double>());
        std::cout << '\n';
      }
      return 0;
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "dembreak: error: %s\n", e.what());
    return 2;
  } catch (const SimulationError& e) {
    std::fprintf(stderr, "dembreak: simulation stopped: %s\n", e.what());
    return 3;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder that cannot be made or written, a full disk: the user's to mend, with the path.
    std::fprintf(stderr, "dembreak: error: %s\n", e.what());
    return 2;
  } catch (const std::ios_base::failure& e) {
    std::fprintf(stderr, "dembreak: error: reading or writing a file failed: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dembreak: internal error: %s\n", e.what());
    return 1;
  }
  return 0;
}
