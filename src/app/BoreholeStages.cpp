// Drilling (physics.md §5.4) and measurement regions around the hole (§7), as stages.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>

#include "analytic/Kirsch.h"
#include "app/Progress.h"
#include "app/Stages.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "measure/Measurement.h"

namespace dembreak {

namespace {

/// Centre of the specimen in x–y: midway between the planar walls facing ±x and ±y, or the
/// domain centre (physics.md §0.1 puts the hole axis there).
VerticalAxis specimen_axis(const Simulation& sim) {
  VerticalAxis a{0.5 * (sim.domain.lo.x + sim.domain.hi.x), 0.5 * (sim.domain.lo.y + sim.domain.hi.y)};
  for (int k = 0; k < 2; ++k) {
    double lo = NAN, hi = NAN;
    for (const auto& w : sim.walls) {
      if (!w.is_plane()) continue;
      if (w.normal[k] > 1.0 - 1e-12) lo = w.point[k];
      if (w.normal[k] < -1.0 + 1e-12) hi = w.point[k];
    }
    if (!std::isnan(lo) && !std::isnan(hi)) (k == 0 ? a.x : a.y) = 0.5 * (lo + hi);
  }
  return a;
}

class DrillStage final : public Stage {
 public:
  double radius = 0.0;
  std::optional<VerticalAxis> axis;
  std::uint64_t steps = 10;                ///< N_d stiffness reductions, the last one deletes
  std::uint64_t cycles_per_step = 5000;    ///< cap of the cycling after each reduction
  double step_until_ratio = 0.01;          ///< … or until R_unb below this
  std::uint64_t final_cycles = 200'000;    ///< cap of the cycling after the deletion
  double final_until_ratio = 0.01;

  std::string type() const override { return "drill"; }
  nlohmann::json run(StageContext& ctx) override {
    Simulation& sim = ctx.sim;
    const VerticalAxis centre = axis ? *axis : specimen_axis(sim);
    // stage_aux: [0] reductions applied, [1] stage cycle when the current cycling began.
    auto& done = ctx.stage_aux[0];
    auto& origin = ctx.stage_aux[1];
    bool resuming = ctx.resumed;
    std::size_t deleted = 0;
    ctx.progress.begin_stage(ctx.stage_name, 0);
    while (done < steps) {
      if (!resuming) {
        const std::uint64_t k = done + 1;
        if (k == steps) {
          deleted = delete_inside(sim, centre);
        } else {
          // s_k = 1 − k/N_d; every spring and stored incremental force with an inside ball is
          // multiplied by s_k / s_{k−1} (physics.md §5.4).
          const double s_prev = 1.0 - static_cast<double>(k - 1) / static_cast<double>(steps);
          const double s_now = 1.0 - static_cast<double>(k) / static_cast<double>(steps);
          soften_inside(sim, centre, s_now / s_prev);
        }
        done = k;
        origin = ctx.stage_cycles;
      }
      resuming = false;
      const bool last = done == steps;
      const std::uint64_t cap = last ? final_cycles : cycles_per_step;
      run_cycles(ctx, origin + cap - std::min(origin + cap, ctx.stage_cycles),
                 last ? final_until_ratio : step_until_ratio);
    }
    ctx.progress.end_stage();
    const double ratio = sim.unbalanced_force_ratio();
    return {{"hole_radius_m", radius},
            {"axis_m", {centre.x, centre.y}},
            {"particles_deleted", deleted},
            {"cycles", ctx.stage_cycles},
            {"unbalanced_ratio", ratio},
            {"reached_ratio", ratio < final_until_ratio}};
  }

 private:
  bool inside(const Simulation& sim, std::size_t i, const VerticalAxis& c) const {
    const Vec3& x = sim.particles.position[i];
    return (x.x - c.x) * (x.x - c.x) + (x.y - c.y) * (x.y - c.y) < radius * radius;
  }

  void soften_inside(Simulation& sim, const VerticalAxis& c, double ratio) const {
    auto& p = sim.particles;
    std::vector<std::uint8_t> in(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i) in[i] = inside(sim, i, c) ? 1 : 0;
    // Linear springs: the ball factors of the inside balls scale by `ratio`; the stored shear
    // force of each affected contact scales with its stiffness, K_s(new)/K_s(old).
    std::vector<double> sf_old = p.stiffness_factor;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (in[i]) p.stiffness_factor[i] *= ratio;
    auto& cs = sim.contacts;
    for (std::size_t k = 0; k < cs.size(); ++k) {
      const std::uint32_t i = cs.a[k], j = cs.b[k];
      if (!in[i] && !in[j]) continue;
      const double before = sim.contact_law.pair(p.radius[i], p.radius[j], sf_old[i], sf_old[j]).ks;
      const double after =
          sim.contact_law.pair(p.radius[i], p.radius[j], p.stiffness_factor[i], p.stiffness_factor[j]).ks;
      cs.shear_force[k] *= before > 0.0 ? after / before : 0.0;
      if (cs.bond[k] >= 0) {
        ParallelBond& b = sim.bonds.bonds[static_cast<std::size_t>(cs.bond[k])];
        b.stiffness_scale *= ratio;
        b.fn *= ratio;
        b.fs *= ratio;
        b.mt *= ratio;
        b.mb *= ratio;
      }
    }
  }

  std::size_t delete_inside(Simulation& sim, const VerticalAxis& c) const {
    std::vector<std::uint8_t> in(sim.particles.size(), 0);
    std::size_t n = 0;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (inside(sim, i, c)) {
        in[i] = 1;
        ++n;
      }
    sim.remove_particles(in);  // their intact bonds become `removed`, not broken (§2.5)
    sim.update_time_step();
    return n;
  }
};

/// Angular sectors of an annulus about the hole axis, with the Kirsch solution beside the DEM
/// stresses (physics.md §7.2, §8a).
class MeasureStage final : public Stage {
 public:
  std::string file;
  std::optional<VerticalAxis> axis;
  double inner_radius = 0.0, outer_radius = 0.0;
  std::uint64_t sectors = 36;
  double sector_width_deg = 0.0;  ///< 0 = 360 / sectors (contiguous)
  bool fold = true;                ///< average θ and θ + 180° (the field is symmetric)
  std::optional<KirschProblem> kirsch;

  std::string type() const override { return "measure"; }
  nlohmann::json run(StageContext& ctx) override {
    const Simulation& sim = ctx.sim;
    const VerticalAxis c = axis ? *axis : specimen_axis(sim);
    const double width = sector_width_deg > 0.0 ? sector_width_deg : 360.0 / static_cast<double>(sectors);
    // The Kirsch columns (if any) follow the DEM ones in the order the comparison reads.
    std::string out = "theta_deg,srr_dem,stt_dem,szz_dem";
    if (kirsch) out += ",srr_analytic,stt_analytic,szz_analytic";
    out += ",srt_dem";
    if (kirsch) out += ",srt_analytic";
    out += ",r_inner_m,r_outer_m,particles,porosity,coordination_number\n";
    const std::uint64_t bins = fold ? sectors / 2 : sectors;
    double max_stt = 0.0;
    for (std::uint64_t k = 0; k < bins; ++k) {
      const double theta = (static_cast<double>(k) + 0.5) * 360.0 / static_cast<double>(sectors);
      std::vector<RegionMeasurement> parts;
      parts.push_back(measure_region(sim, annular_sector(c, inner_radius, outer_radius, theta, width)));
      if (fold) parts.push_back(measure_region(sim, annular_sector(c, inner_radius, outer_radius, theta + 180.0, width)));
      // Particle-weighted mean of the folded halves (each is a Love–Weber average).
      double n = 0, rr = 0, tt = 0, zz = 0, rt = 0, por = 0, coord = 0;
      for (const auto& m : parts) {
        const double w = static_cast<double>(m.particles);
        n += w;
        rr += w * m.cylindrical_stress.rr;
        tt += w * m.cylindrical_stress.tt;
        zz += w * m.cylindrical_stress.zz;
        rt += w * m.cylindrical_stress.rt;
        por += m.porosity / static_cast<double>(parts.size());
        coord += w * m.coordination_number;
      }
      if (n > 0) rr /= n, tt /= n, zz /= n, rt /= n, coord /= n;
      max_stt = std::max(max_stt, tt);
      fmt::format_to(std::back_inserter(out), "{:.3f},{:.6f},{:.6f},{:.6f}", theta, rr / 1e6, tt / 1e6, zz / 1e6);
      double a_rr = 0, a_tt = 0, a_zz = 0, a_rt = 0;
      if (kirsch) {
        // The Kirsch field averaged over the sector's radial extent (area-weighted, 64 points).
        double wsum = 0;
        for (int q = 0; q < 64; ++q) {
          const double r = inner_radius + (outer_radius - inner_radius) * (q + 0.5) / 64.0;
          const CylindricalStress st = kirsch_stress(*kirsch, r, theta * std::numbers::pi / 180.0);
          a_rr += r * st.rr, a_tt += r * st.tt, a_zz += r * st.zz, a_rt += r * st.rt, wsum += r;
        }
        a_rr /= wsum, a_tt /= wsum, a_zz /= wsum, a_rt /= wsum;
        fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f}", a_rr / 1e6, a_tt / 1e6, a_zz / 1e6);
      }
      fmt::format_to(std::back_inserter(out), ",{:.6f}", rt / 1e6);
      if (kirsch) fmt::format_to(std::back_inserter(out), ",{:.6f}", a_rt / 1e6);
      fmt::format_to(std::back_inserter(out), ",{:.6e},{:.6e},{},{:.6f},{:.4f}\n", inner_radius, outer_radius,
                     static_cast<std::size_t>(n), por, coord);
    }
    write_file_atomically(ctx.out_dir / file, out);
    return {{"file", file}, {"sectors", bins}, {"max_stt_Pa", max_stt}};
  }
};

/// Runs a plotting script of tools/ (matplotlib) on a CSV of this run, like the study's figures.
class FigureStage final : public Stage {
 public:
  std::string script, input, output, title;
  std::string type() const override { return "figure"; }
  nlohmann::json run(StageContext& ctx) override {
    const char* env = std::getenv("DEMBREAK_PYTHON");
    // Debian's interpreter is the one python3-matplotlib installs into.
    const std::string python = env ? env : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
    auto quote = [](const std::string& v) {
      std::string q = "'";
      for (const char ch : v) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      return q + "'";
    };
    const std::string cmd = fmt::format("{} {} {} {} {}", quote(python),
                                        quote(std::string(DEMBREAK_TOOLS_DIR) + "/plot_" + script + ".py"),
                                        quote((ctx.out_dir / input).string()), quote((ctx.out_dir / output).string()),
                                        quote(title));
    const int rc = std::system(cmd.c_str());
    if (rc != 0)
      throw SimulationError(fmt::format("stage '{}': the plot script failed (status {}): {}; it needs python3 with "
                                        "matplotlib (Debian: python3-matplotlib; or set DEMBREAK_PYTHON)",
                                        name, rc, cmd));
    return {{"figure", output}};
  }
};

}  // namespace

std::unique_ptr<Stage> make_borehole_stage(const std::string& type, Config& cfg, const Simulation&) {
  auto read_axis = [&](std::optional<VerticalAxis>& axis) {
    if (!cfg.has("axis")) return;
    const Vec3 v = cfg.vec3("axis", Dimension::length, std::nullopt);
    axis = VerticalAxis{v.x, v.y};
  };
  if (type == "drill") {
    auto s = std::make_unique<DrillStage>();
    s->radius = cfg.quantity("radius", Dimension::length, std::nullopt, Range::positive());
    read_axis(s->axis);
    s->steps = static_cast<std::uint64_t>(cfg.integer("steps", 10, 1, 1000));
    s->cycles_per_step = static_cast<std::uint64_t>(cfg.integer("cycles_per_step", 5000, 0, std::int64_t{1} << 40));
    s->step_until_ratio = cfg.number("step_until_ratio", 0.01, Range::positive());
    s->final_cycles = static_cast<std::uint64_t>(cfg.integer("final_cycles", 200'000, 0, std::int64_t{1} << 40));
    s->final_until_ratio = cfg.number("until_ratio", 0.01, Range::positive());
    return s;
  }
  if (type == "measure") {
    auto s = std::make_unique<MeasureStage>();
    s->file = cfg.string("file", "sectors.csv");
    read_axis(s->axis);
    s->inner_radius = cfg.quantity("inner_radius", Dimension::length, std::nullopt, Range::non_negative());
    s->outer_radius = cfg.quantity("outer_radius", Dimension::length, std::nullopt, Range::positive());
    if (!(s->outer_radius > s->inner_radius))
      cfg.fail("outer_radius", fmt::format("{} m must exceed inner_radius = {} m", s->outer_radius, s->inner_radius));
    s->sectors = static_cast<std::uint64_t>(cfg.integer("sectors", 36, 2, 3600));
    s->sector_width_deg = cfg.quantity("sector_width", Dimension::angle, 0.0, {0.0, 360.0, false, false});
    s->fold = cfg.boolean("fold", true);
    if (s->fold && s->sectors % 2 != 0) cfg.fail("sectors", "must be even when fold = true");
    if (cfg.is_table("kirsch")) {
      Config k = cfg.table("kirsch");
      KirschProblem p{};
      p.sigma_H = k.quantity("sigma_H", Dimension::stress, std::nullopt);
      p.sigma_h = k.quantity("sigma_h", Dimension::stress, std::nullopt);
      p.sigma_v = k.quantity("sigma_v", Dimension::stress, std::nullopt);
      p.poisson_ratio = k.number("poisson_ratio", 0.2, {-1.0, 0.5, true, true});
      p.hole_radius = k.quantity("hole_radius", Dimension::length, std::nullopt, Range::positive());
      k.finish();
      if (s->inner_radius < p.hole_radius)
        cfg.fail("inner_radius", "must not be smaller than kirsch.hole_radius (the field is defined outside the hole)");
      s->kirsch = p;
    }
    return s;
  }
  if (type == "figure") {
    auto s = std::make_unique<FigureStage>();
    s->script = cfg.choice("script", std::nullopt, {"wall_stress"});
    s->input = cfg.string("input", std::nullopt);
    s->output = cfg.string("output", std::nullopt);
    s->title = cfg.string("title", "");
    return s;
  }
  return nullptr;
}

}  // namespace dembreak
