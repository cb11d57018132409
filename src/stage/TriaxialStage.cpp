// The `triaxial` stage: drained triaxial compression of the current specimen at
// several confining stresses, each from the same starting state, with the curves, the peaks,
// E50, ν and the Mohr–Coulomb fit σ1 = C0 + N σ3 of the peaks (docs/model.md §8b's C0 and N).
#include <fmt/format.h>

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/ParameterReader.h"
#include "measure/InertialNumber.h"
#include "stage/Progress.h"
#include "stage/StageParameters.h"
#include "stage/StageProgress.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"
#include "triaxial/TriaxialParameters.h"
#include "triaxial/TriaxialTest.h"

namespace dembreak {

namespace {

std::string curve_csv(const TriaxialResult& r, const TriaxialBox& box) {
  const char* axes = "xyz";
  std::string out = fmt::format(
      "cycles,axial_strain,lateral_strain_{},lateral_strain_{},volumetric_strain,sigma1_Pa,sigma3_Pa,"
      "deviatoric_stress_Pa,cracks_tension,cracks_shear,inertial_number,bulk_axial_strain,bulk_lateral_strain_{},"
      "bulk_lateral_strain_{}\n",
      axes[box.lateral_axis[0]], axes[box.lateral_axis[1]], axes[box.lateral_axis[0]], axes[box.lateral_axis[1]]);
  for (const TriaxialSample& p : r.curve)
    out += fmt::format("{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{},{:.6e},{:.9e},{:.9e},{:.9e}\n",
                       p.cycles, p.axial_strain, p.lateral_strain[0], p.lateral_strain[1], p.volumetric_strain,
                       p.axial_stress, p.lateral_stress, p.deviatoric_stress, p.cracks_tension, p.cracks_shear,
                       p.inertial_number, p.bulk_axial_strain, p.bulk_lateral_strain[0], p.bulk_lateral_strain[1]);
  return out;
}

nlohmann::json peak_report(const TriaxialResult& r, const std::string& file) {
  const TriaxialSample& peak = r.curve[r.peak];
  return {{"sigma3_Pa", r.confining_stress},
          {"peak_sigma1_Pa", peak.axial_stress},
          {"peak_deviatoric_stress_Pa", peak.deviatoric_stress},
          {"sigma3_at_peak_Pa", peak.lateral_stress},
          {"axial_strain_at_peak", peak.axial_strain},
          {"volumetric_strain_at_peak", peak.volumetric_strain},
          {"E50_Pa", r.elastic.young_modulus_50},
          {"poisson", r.elastic.poisson_ratio},
          {"poisson_bulk", r.bulk_poisson_ratio},
          {"E10_Pa", r.initial.modulus},
          {"poisson_10", r.initial.poisson_ratio},
          {"poisson_bulk_10", r.bulk_initial.poisson_ratio},
          {"inertial_number_max", r.inertial_number_max},
          {"peak_passed", r.peak_passed},
          {"stop", to_string(r.stop)},
          {"loading_cycles", r.curve.back().cycles},
          {"final_axial_strain", r.curve.back().axial_strain},
          {"platen_velocity_m_per_s", r.platen_velocity},
          {"cracks_tension", r.curve.back().cracks_tension},
          {"cracks_shear", r.curve.back().cracks_shear},
          {"isotropic_converged", r.isotropic_converged},
          {"isotropic_cycles", r.isotropic_cycles},
          {"isotropic_unbalanced_ratio", r.isotropic_unbalanced_ratio},
          {"isotropic_largest_miss_Pa", r.isotropic_largest_miss},
          {"isotropic_cracks_tension", r.isotropic_cracks_tension},
          {"isotropic_cracks_shear", r.isotropic_cracks_shear},
          {"file", file}};
}

class TriaxialStage final : public Stage {
 public:
  TriaxialSettings settings;
  std::vector<double> confining_stresses;
  std::string file_prefix = "triaxial", report_file = "triaxial.json";

  std::string type() const override { return "triaxial"; }

  nlohmann::json run(StageContext& ctx) override {
    // Every confinement starts from a copy of the current model, so the runs are independent and
    // the model after the stage is the one before it. The copies do not write history rows; an
    // interrupt saves the model as it was at the start of the stage (marked begun), and a resume
    // reruns every confinement from it: the same results.
    nlohmann::json block{{"axis", std::string(1, "xyz"[settings.axis])},
                         {"strain_rate_per_s", settings.axial_strain_rate},
                         {"max_axial_strain", settings.max_axial_strain},
                         {"post_peak_drop", settings.post_peak_drop},
                         {"particles", ctx.sim.particles.size()}};
    nlohmann::json peaks = nlohmann::json::array(), warnings = nlohmann::json::array();
    std::vector<double> sigma3, sigma1;
    const TriaxialBox box = find_triaxial_box(ctx.sim, settings.axis);
    const std::vector<Confinement> runs = run_confinements(ctx);
    std::uint64_t total_cycles = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const double confining = confining_stresses[k];
      const TriaxialResult& r = runs[k].result;
      total_cycles += runs[k].cycles;
      const std::string file = fmt::format("{}_{:g}MPa.csv", file_prefix, confining / 1e6);
      write_file_atomically(ctx.out_dir / file, curve_csv(r, box));
      peaks.push_back(peak_report(r, file));
      sigma3.push_back(confining);
      sigma1.push_back(r.curve[r.peak].axial_stress);
      if (r.inertial_number_max > quasi_static_inertial_number)
        warnings.push_back(
            fmt::format("sigma3 = {:g} MPa: inertial number {:.3g} > {:g}, not quasi-static "
                        "(docs/model.md §3.5); lower strain_rate",
                        confining / 1e6, r.inertial_number_max, quasi_static_inertial_number));
      if (!r.isotropic_converged)
        warnings.push_back(
            fmt::format("sigma3 = {:g} MPa: the isotropic phase stopped at isotropic_max_cycles = {} "
                        "before every wall was within tolerance with R_unb < until_ratio",
                        confining / 1e6, settings.isotropic_max_cycles));
      if (!r.peak_passed)
        warnings.push_back(
            fmt::format("sigma3 = {:g} MPa: stopped at max_axial_strain before q fell by "
                        "post_peak_drop; the peak is the largest q so far",
                        confining / 1e6));
    }
    block["peaks"] = peaks;
    if (confining_stresses.size() >= 2) {
      try {
        const MohrCoulombFit f = fit_mohr_coulomb(sigma3, sigma1);
        block["cohesion_Pa"] = f.cohesion;
        block["friction_angle_deg"] = f.friction_angle_deg;
        block["uniaxial_strength_Pa"] = f.uniaxial_strength;
        block["flow_factor"] = f.flow_factor;
        block["residuals_Pa"] = f.residuals;
        block["rms_residual_Pa"] = f.rms_residual;
      } catch (const std::invalid_argument& e) {
        warnings.push_back(fmt::format("no Mohr-Coulomb fit: {}", e.what()));
      }
    }
    block["warnings"] = warnings;
    nlohmann::json file_block = block;
    file_block["file_prefix"] = file_prefix;
    write_file_atomically(ctx.out_dir / report_file, file_block.dump(2) + "\n");
    return {{"triaxial", block}, {"report_file", report_file}, {"cycles", total_cycles}};
  }

 private:
  struct Confinement {
    TriaxialResult result;
    std::uint64_t cycles = 0;
  };

  /// One confinement on a copy of the current model. No history rows, VTK frames or periodic
  /// checkpoints from the copy; an interrupt saves the model as it was at the start of the stage
  /// (`save_start`).
  Confinement run_confinement(StageContext& ctx, std::size_t k, Progress& progress,
                              const std::function<void(const std::filesystem::path&)>& save_start) const {
    const double confining = confining_stresses[k];
    Simulation model = ctx.sim;
    StageContext sub{.sim = model,
                     .rng = ctx.rng,
                     .history = ctx.history,
                     .progress = progress,
                     .stage_name = ctx.stage_name,
                     .stage_index = ctx.stage_index,
                     .stage_count = ctx.stage_count,
                     .history_interval = 0,
                     .out_dir = ctx.out_dir,
                     .unbalanced_ratio = {},  // the copy's whole-specimen R_unb
                     .checkpoint_interval = 0,
                     .save_checkpoint = [&save_start](const std::filesystem::path& path, const nlohmann::json*) {
                       save_start(path);
                     },
                     .vtk_interval = 0,  // no VTK frames of the copies
                     .write_vtk_frame = {}};
    TriaxialSettings s = settings;
    s.confining_stress = confining;
    Confinement c;
    try {
      c.result = run_triaxial_test(model, s, [&sub](std::uint64_t n) { run_cycles(sub, n, 0.0); });
    } catch (const std::invalid_argument& e) {
      throw SimulationError(fmt::format("stage '{}' at sigma3 = {:g} MPa: no E50 or nu from the curve: {}", name,
                                        confining / 1e6, e.what()));
    }
    c.cycles = sub.stage_cycles;
    return c;
  }

  /// Every confinement, from the same starting state. With more than one OpenMP thread and more
  /// than one confinement the copies run side by side, one thread each: the force loop of a few
  /// thousand balls gains little from a second thread, independent copies gain it all. Each
  /// copy's result is then the one --threads 1 gives, whatever order the copies finish in.
  std::vector<Confinement> run_confinements(StageContext& ctx) const {
    const std::size_t n = confining_stresses.size();
    std::vector<Confinement> out(n);
    std::mutex save_mutex;
    bool saved = false;
    TriaxialProgress confinements = ctx.stage_state.load<TriaxialProgress>();
    // Marked begun, so that the resume keeps this stage's name once; it reruns every confinement.
    const std::function<void(const std::filesystem::path&)> save_start = [&](const std::filesystem::path& path) {
      const std::lock_guard<std::mutex> lock(save_mutex);
      if (saved) return;
      confinements.begun = true;
      ctx.stage_state.store(confinements);
      ctx.save_checkpoint(path, nullptr);
      saved = true;
    };
    const std::size_t workers = std::min<std::size_t>(n, static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
    if (workers <= 1) {
      for (std::size_t k = 0; k < n; ++k) {
        ctx.progress.begin_stage(fmt::format("{} sigma3={:g} MPa", ctx.stage_name, confining_stresses[k] / 1e6), 0);
        out[k] = run_confinement(ctx, k, ctx.progress, save_start);
        ctx.progress.end_stage();
      }
      return out;
    }
    ctx.progress.begin_stage(fmt::format("{}: {} confinements, {} at a time", ctx.stage_name, n, workers), 0);
    std::vector<std::exception_ptr> errors(n);
    std::atomic<std::size_t> next{0};
    std::vector<std::thread> pool;
    pool.reserve(workers);
    for (std::size_t w = 0; w < workers; ++w)
      pool.emplace_back([&] {
        omp_set_num_threads(1);
        Progress silent(false);
        for (std::size_t k = next++; k < n; k = next++) {
          try {
            out[k] = run_confinement(ctx, k, silent, save_start);
          } catch (...) {
            errors[k] = std::current_exception();
          }
        }
      });
    for (auto& t : pool) t.join();
    ctx.progress.end_stage();
    for (const auto& e : errors)
      if (e) std::rethrow_exception(e);  // in confinement order, so the error reported does not depend on timing
    return out;
  }
};

}  // namespace

std::unique_ptr<Stage> make_triaxial_stage(Config& cfg, const StageSetting& setting) {
  const Simulation& sim = setting.sim;
  auto s = std::make_unique<TriaxialStage>();
  TriaxialSettings& t = s->settings;
  s->confining_stresses = read_list_parameter(cfg, confining_stresses_parameter);
  for (std::size_t k = 0; k < s->confining_stresses.size(); ++k) {
    const double v = s->confining_stresses[k];
    if (v < 0.0)
      cfg.fail("confining_stresses",
               fmt::format("element {} = {:g} MPa is tensile: stresses are compression positive and the lateral "
                           "servo walls cannot pull; give values >= 0",
                           k, v / 1e6));
    for (std::size_t j = 0; j < k; ++j)
      if (s->confining_stresses[j] == v)
        cfg.fail("confining_stresses", fmt::format("element {} = {:g} MPa repeats element {}; give each "
                                                   "confining stress once",
                                                   k, v / 1e6, j));
  }
  t.axis = cfg.choice("axis", "z", {"x", "y", "z"})[0] - 'x';
  try {
    (void)find_triaxial_box(sim, t.axis);
  } catch (const InputError& e) {
    cfg.fail("axis", e.what());
  }
  ParameterReader read(cfg, triaxial_parameters, t);
  read("strain_rate");
  read("max_axial_strain");
  read("post_peak_drop");
  read("sample_interval");
  read("ramp_cycles");
  read("tolerance");
  read("until_ratio");
  read("isotropic_max_cycles", static_cast<double>(t.ramp_cycles + 200'000));
  read("max_cycles");
  read("relaxation");
  read("servo_speed_factor");
  s->file_prefix = cfg.output_name("file_prefix", "triaxial");
  if (s->file_prefix.empty()) cfg.fail("file_prefix", "must not be empty");
  s->report_file = cfg.output_name("report_file", "triaxial.json");
  if (s->report_file.empty()) cfg.fail("report_file", "must not be empty");
  return s;
}

}  // namespace dembreak
