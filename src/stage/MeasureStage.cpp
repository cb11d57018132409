// The `measure` stage: measurement regions around the hole or in the specimen (docs/model.md §7), one
// CSV per region set, with the Kirsch (§8a) or Risnes (§8b) field averaged over the same regions.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <optional>
#include <vector>

#include "analytic/Kirsch.h"
#include "analytic/Risnes.h"
#include "core/Error.h"
#include "io/AtomicFile.h"
#include "io/ParameterReader.h"
#include "measure/Measurement.h"
#include "stage/MaterialProperties.h"
#include "stage/StageParameters.h"
#include "stage/StageRegistry.h"
#include "stage/StageSupport.h"

namespace dembreak {

namespace {

/// Why `region` is not inside the specimen bounded by the walls, or "" if it is. A column spans
/// the platens by definition, so only walls with a horizontal normal (or a vertical cylinder)
/// bound it; a sphere is checked against every wall. Sectors are checked as their full annulus.
std::string region_outside_walls(const Simulation& sim, const Region& region) {
  constexpr double slack = 1e-9;  // [m]: a region touching a wall is inside
  for (const auto& w : sim.walls) {
    if (w.is_plane()) {
      const bool vertical_normal = std::abs(w.normal.z) > 1.0 - 1e-12;
      const double horizontal = std::hypot(w.normal.x, w.normal.y);
      double gap = 0.0;
      if (const auto* sp = std::get_if<SphereRegion>(&region)) {
        gap = w.distance(sp->centre) - sp->radius;
      } else if (vertical_normal) {
        continue;
      } else if (const auto* d = std::get_if<DiscColumn>(&region)) {
        gap = w.distance({d->x, d->y, w.point.z}) - d->radius * horizontal;
      } else if (const auto* r = std::get_if<RectangleColumn>(&region)) {
        gap = std::min({w.distance({r->x_lo, r->y_lo, w.point.z}), w.distance({r->x_hi, r->y_lo, w.point.z}),
                        w.distance({r->x_lo, r->y_hi, w.point.z}), w.distance({r->x_hi, r->y_hi, w.point.z})});
      } else if (const auto* a = std::get_if<AnnularColumn>(&region)) {
        gap = w.distance({a->axis.x, a->axis.y, w.point.z}) - a->outer_radius * horizontal;
      }
      if (gap < -slack) return fmt::format("it reaches {:.4g} m beyond wall '{}'", -gap, w.name);
    } else if (w.inside && std::abs(w.normal.z) > 1.0 - 1e-12) {
      // Vertical cylinder around the specimen: the region's farthest point from its axis.
      const auto rho = [&](double x, double y) { return std::hypot(x - w.point.x, y - w.point.y); };
      double reach = 0.0;
      if (const auto* sp = std::get_if<SphereRegion>(&region)) reach = rho(sp->centre.x, sp->centre.y) + sp->radius;
      else if (const auto* d = std::get_if<DiscColumn>(&region)) reach = rho(d->x, d->y) + d->radius;
      else if (const auto* r = std::get_if<RectangleColumn>(&region))
        reach = std::max({rho(r->x_lo, r->y_lo), rho(r->x_hi, r->y_lo), rho(r->x_lo, r->y_hi), rho(r->x_hi, r->y_hi)});
      else if (const auto* a = std::get_if<AnnularColumn>(&region)) reach = rho(a->axis.x, a->axis.y) + a->outer_radius;
      if (reach > w.radius + slack)
        return fmt::format("it reaches {:.4g} m beyond the cylinder wall '{}' (radius {:.4g} m)", reach - w.radius,
                           w.name, w.radius);
    }
  }
  return "";
}

/// Area-weighted mean of a field over the annulus r ∈ [r0, r1), θ ∈ [θ0, θ0 + width) (degrees):
/// the analytic value a DEM region of that shape should be compared with (docs/model.md §7.1).
template <class Field>
CylindricalStress annulus_average(Field field, double r0, double r1, double theta0_deg, double width_deg) {
  constexpr int nr = 64, nt = 32;
  CylindricalStress sum{};
  double wsum = 0.0;
  for (int q = 0; q < nr; ++q) {
    const double r = r0 + (r1 - r0) * (q + 0.5) / nr;
    for (int t = 0; t < nt; ++t) {
      const double theta = (theta0_deg + width_deg * (t + 0.5) / nt) * std::numbers::pi / 180.0;
      const CylindricalStress st = field(r, theta);
      sum.rr += r * st.rr, sum.tt += r * st.tt, sum.zz += r * st.zz, sum.rt += r * st.rt;
      wsum += r;
    }
  }
  sum.rr /= wsum, sum.tt /= wsum, sum.zz /= wsum, sum.rt /= wsum;
  return sum;
}

/// Particle-weighted mean of the cylindrical stresses of several regions (each a Love–Weber
/// average), with their porosity and coordination number.
struct CombinedMeasurement {
  double n = 0, rr = 0, tt = 0, zz = 0, rt = 0, porosity = 0, coordination = 0, sliding_fraction = 0;
};
CombinedMeasurement combine(const std::vector<RegionMeasurement>& parts) {
  CombinedMeasurement c;
  double volume = 0.0, solid = 0.0;
  std::size_t frictional = 0, sliding = 0;
  for (const auto& m : parts) {
    frictional += m.frictional_contacts;
    sliding += m.sliding_contacts;
    const double w = static_cast<double>(m.particles);
    c.n += w;
    c.rr += w * m.cylindrical_stress.rr;
    c.tt += w * m.cylindrical_stress.tt;
    c.zz += w * m.cylindrical_stress.zz;
    c.rt += w * m.cylindrical_stress.rt;
    c.coordination += w * m.coordination_number;
    volume += m.region_volume;
    solid += m.solid_volume;
  }
  if (c.n > 0) c.rr /= c.n, c.tt /= c.n, c.zz /= c.n, c.rt /= c.n, c.coordination /= c.n;
  c.porosity = volume > 0.0 ? 1.0 - solid / volume : 0.0;
  c.sliding_fraction = frictional > 0 ? static_cast<double>(sliding) / static_cast<double>(frictional) : 0.0;
  return c;
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / n, mb += b[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    sab += (a[i] - ma) * (b[i] - mb), saa += (a[i] - ma) * (a[i] - ma), sbb += (b[i] - mb) * (b[i] - mb);
  // Undefined (NaN, null in JSON) when either series is constant, e.g. two bins at 45° and 135°.
  const double floor = 1e-12 * (std::abs(ma) + std::abs(mb) + 1.0) * (std::abs(ma) + std::abs(mb) + 1.0) * n;
  return saa > floor && sbb > floor ? sab / std::sqrt(saa * sbb) : NAN;
}

/// Least-squares amplitude c of f(θ) ≈ m + c cos 2θ over the bins (θ in degrees).
double cos2theta_amplitude(const std::vector<double>& theta_deg, const std::vector<double>& f) {
  const double n = static_cast<double>(f.size());
  double mc = 0, mf = 0;
  for (std::size_t i = 0; i < f.size(); ++i) mc += std::cos(2 * theta_deg[i] * std::numbers::pi / 180) / n, mf += f[i] / n;
  double scf = 0, scc = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const double c = std::cos(2 * theta_deg[i] * std::numbers::pi / 180) - mc;
    scf += c * (f[i] - mf), scc += c * c;
  }
  // Undefined (NaN, null in JSON) when the bins do not sample cos 2θ (e.g. only 45° and 135°).
  return scc > 1e-9 * n ? scf / scc : NAN;
}

enum class RegionSet { sectors, rings, spheres, columns };

/// Rectangle columns tiling [x0, x1) × [y0, y1) in n_x × n_y cells, row by row from y0.
std::vector<Region> rectangle_grid(double x0, double y0, double x1, double y1, std::array<int, 2> cells) {
  std::vector<Region> out;
  for (int j = 0; j < cells[1]; ++j)
    for (int i = 0; i < cells[0]; ++i)
      out.emplace_back(RectangleColumn{std::lerp(x0, x1, static_cast<double>(i) / cells[0]),
                                       std::lerp(y0, y1, static_cast<double>(j) / cells[1]),
                                       std::lerp(x0, x1, static_cast<double>(i + 1) / cells[0]),
                                       std::lerp(y0, y1, static_cast<double>(j + 1) / cells[1])});
  return out;
}

/// A set of measurement regions (docs/model.md §7.1) written as one CSV: annular sectors or rings
/// about the hole axis in cylindrical components (§7.2), with the Kirsch (§8a) or Risnes (§8b)
/// field averaged over the same region beside them; or spheres and vertical columns in
/// Cartesian components. Compression positive; stresses in MPa.
class MeasureStage final : public Stage {
 public:
  RegionSet set = RegionSet::sectors;
  std::string file;
  std::optional<VerticalAxis> axis;
  // sectors and rings
  double inner_radius = 0.0, outer_radius = 0.0;
  std::uint64_t sectors = 36;
  double sector_width_deg = 0.0;  ///< 0 = 360 / sectors (contiguous)
  bool fold = true;               ///< average θ and θ + 180° (the field is symmetric)
  std::uint64_t rings = 10;        ///< rings between inner_radius and outer_radius when no `radii`
  std::vector<double> ring_edges;  ///< rings: r_0 < r_1 < … (m)
  std::optional<KirschProblem> kirsch;
  std::optional<RisnesProblem> risnes;
  std::optional<MeasuredMaterial> measured;  ///< where the analytic ν (and C, φ) came from, if not the table
  // spheres and columns
  std::vector<Region> regions;
  std::array<int, 2> grid_cells{1, 1};
  bool grid_spans_walls = false;  ///< columns: tile the box between the lateral walls at run time

  std::string type() const override { return "measure"; }
  nlohmann::json run(StageContext& ctx) override {
    const Simulation& sim = ctx.sim;
    const VerticalAxis c = axis ? *axis : lateral_extent(sim).centre();
    if (grid_spans_walls) {
      const LateralExtent e = lateral_extent(sim);
      if (!e.planar_walls)
        throw InputError(fmt::format("stage '{}': grid span = \"walls\" needs planar walls facing +x, -x, +y and -y",
                                     name));
      regions = rectangle_grid(e.box[0], e.box[1], e.box[2], e.box[3], grid_cells);
    }
    check_inside(sim, c);
    switch (set) {
      case RegionSet::sectors: return run_sectors(ctx, c);
      case RegionSet::rings: return run_rings(ctx, c);
      default: return run_cartesian(ctx);
    }
  }

 private:
  void check_inside(const Simulation& sim, const VerticalAxis& c) const {
    std::vector<Region> all = regions;
    if (set == RegionSet::sectors) all.push_back(annular_ring(c, inner_radius, outer_radius));
    if (set == RegionSet::rings) all.push_back(annular_ring(c, ring_edges.front(), ring_edges.back()));
    for (std::size_t k = 0; k < all.size(); ++k) {
      const std::string why = region_outside_walls(sim, all[k]);
      if (why.empty()) continue;
      const std::string what = set == RegionSet::sectors ? "outer_radius"
                               : set == RegionSet::rings ? "the outermost ring"
                                                         : fmt::format("region {}", k);
      throw InputError(fmt::format("stage '{}': measurement region outside the specimen: {} {}", name, what, why));
    }
  }

  nlohmann::json measured_json() const {
    return {{"summary", measured->summary},
            {"poisson_source", poisson_key(measured->poisson_source)},
            {"poisson_ratio_confinements_Pa", measured->poisson_sigma3_Pa},
            {"mohr_coulomb_refit_confinements_Pa", measured->fit_sigma3_Pa}};
  }

  nlohmann::json run_sectors(StageContext& ctx, const VerticalAxis& c) const {
    const Simulation& sim = ctx.sim;
    const double width = sector_width_deg > 0.0 ? sector_width_deg : 360.0 / static_cast<double>(sectors);
    // The Kirsch columns (if any) follow the DEM ones in the order the comparison reads.
    std::string out = "theta_deg,srr_dem_MPa,stt_dem_MPa,szz_dem_MPa";
    if (kirsch) out += ",srr_analytic_MPa,stt_analytic_MPa,szz_analytic_MPa";
    out += ",srt_dem_MPa";
    if (kirsch) out += ",srt_analytic_MPa";
    out += ",r_inner_m,r_outer_m,particles,porosity,coordination_number,sliding_fraction\n";
    const std::uint64_t bins = fold ? sectors / 2 : sectors;
    double max_stt = 0.0;
    std::vector<double> thetas, stt_dem, stt_an, szz_dem, szz_an;
    for (std::uint64_t k = 0; k < bins; ++k) {
      const double theta = (static_cast<double>(k) + 0.5) * 360.0 / static_cast<double>(sectors);
      std::vector<RegionMeasurement> parts;
      parts.push_back(measure_region(sim, annular_sector(c, inner_radius, outer_radius, theta, width)));
      if (fold) parts.push_back(measure_region(sim, annular_sector(c, inner_radius, outer_radius, theta + 180.0, width)));
      const CombinedMeasurement m = combine(parts);
      max_stt = std::max(max_stt, m.tt);
      thetas.push_back(theta);
      stt_dem.push_back(m.tt / 1e6);
      szz_dem.push_back(m.zz / 1e6);
      fmt::format_to(std::back_inserter(out), "{:.3f},{:.6f},{:.6f},{:.6f}", theta, m.rr / 1e6, m.tt / 1e6, m.zz / 1e6);
      CylindricalStress a{};
      if (kirsch) {
        a = annulus_average([&](double r, double t) { return kirsch_stress(*kirsch, r, t); }, inner_radius,
                            outer_radius, theta - 0.5 * width, width);
        stt_an.push_back(a.tt / 1e6);
        szz_an.push_back(a.zz / 1e6);
        fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f}", a.rr / 1e6, a.tt / 1e6, a.zz / 1e6);
      }
      fmt::format_to(std::back_inserter(out), ",{:.6f}", m.rt / 1e6);
      if (kirsch) fmt::format_to(std::back_inserter(out), ",{:.6f}", a.rt / 1e6);
      fmt::format_to(std::back_inserter(out), ",{:.6e},{:.6e},{},{:.6f},{:.4f},{:.4f}\n", inner_radius, outer_radius,
                     static_cast<std::size_t>(m.n), m.porosity, m.coordination, m.sliding_fraction);
    }
    write_file_atomically(ctx.out_dir / file, out);
    nlohmann::json result{{"file", file},           {"regions", "sectors"},
                          {"sectors", bins},        {"max_stt_Pa", max_stt},
                          {"szz_cos2theta_amplitude_MPa", cos2theta_amplitude(thetas, szz_dem)}};
    if (kirsch) {
      // The acceptance measures of the Kirsch comparison (docs/model.md §8a): RMS difference and
      // correlation of σθθ over the bins, and the cos 2θ amplitude of σzz, DEM and analytic.
      double rms = 0.0;
      for (std::size_t k = 0; k < stt_dem.size(); ++k) rms += (stt_dem[k] - stt_an[k]) * (stt_dem[k] - stt_an[k]);
      rms = std::sqrt(rms / static_cast<double>(stt_dem.size()));
      result["kirsch"] = {{"stt_rms_difference_MPa", rms},
                          {"stt_correlation", pearson(stt_dem, stt_an)},
                          {"szz_cos2theta_amplitude_analytic_MPa", cos2theta_amplitude(thetas, szz_an)},
                          {"poisson_ratio", kirsch->poisson_ratio}};
      if (measured) result["kirsch"]["properties_from"] = measured_json();
    }
    return result;
  }

  nlohmann::json run_rings(StageContext& ctx, const VerticalAxis& c) const {
    const Simulation& sim = ctx.sim;
    std::optional<RisnesCylinder> cyl;
    if (risnes) cyl.emplace(*risnes);
    const bool analytic = kirsch || risnes;
    std::string out = "r_mm,sr_dem_MPa,st_dem_MPa,sz_dem_MPa";
    if (analytic) out += ",sr_analytic_MPa,st_analytic_MPa,sz_analytic_MPa";
    out += ",srt_dem_MPa,r_inner_m,r_outer_m,particles,porosity,coordination_number,sliding_fraction\n";
    double peak_st = -INFINITY, peak_r = 0.0, peak_r0 = 0.0, peak_r1 = 0.0, worst_far = 0.0;
    nlohmann::json far = nlohmann::json::array();
    for (std::size_t k = 0; k + 1 < ring_edges.size(); ++k) {
      const double r0 = ring_edges[k], r1 = ring_edges[k + 1], mid = 0.5 * (r0 + r1);
      const CombinedMeasurement m = combine({measure_region(sim, annular_ring(c, r0, r1))});
      if (m.tt > peak_st) peak_st = m.tt, peak_r = mid, peak_r0 = r0, peak_r1 = r1;
      fmt::format_to(std::back_inserter(out), "{:.4f},{:.6f},{:.6f},{:.6f}", mid * 1e3, m.rr / 1e6, m.tt / 1e6,
                     m.zz / 1e6);
      if (analytic) {
        CylindricalStress a{};
        if (kirsch) {
          a = annulus_average([&](double r, double t) { return kirsch_stress(*kirsch, r, t); }, r0, r1, 0.0, 360.0);
        } else {
          // Risnes is defined on [R_i, R_o] only; a ring reaching past it is averaged over its part inside.
          const double lo = std::max(r0, risnes->inner_radius), hi = std::min(r1, risnes->outer_radius);
          if (hi > lo)
            a = annulus_average(
                [&](double r, double) {
                  const AxisymmetricStress s = cyl->stress(r);
                  return CylindricalStress{s.r, s.theta, 0.0, s.z};
                },
                lo, hi, 0.0, 360.0);
          // Within 10 % of the profile beyond r = 2 R_i, where it hardly depends on C and φ (§8b).
          if (r0 >= 2.0 * risnes->inner_radius && hi > lo) {
            const double dr = std::abs(m.rr - a.rr) / std::abs(a.rr), dt = std::abs(m.tt - a.tt) / std::abs(a.tt);
            worst_far = std::max({worst_far, dr, dt});
          }
        }
        fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f}", a.rr / 1e6, a.tt / 1e6, a.zz / 1e6);
      }
      fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6e},{:.6e},{},{:.6f},{:.4f},{:.4f}\n", m.rt / 1e6, r0, r1,
                     static_cast<std::size_t>(m.n), m.porosity, m.coordination, m.sliding_fraction);
    }
    write_file_atomically(ctx.out_dir / file, out);
    std::string curve_file;
    if (cyl) {
      // The continuous profile for the figure, beside the ring averages.
      const std::filesystem::path f(file);
      curve_file = (f.parent_path() / (f.stem().string() + "_analytic" + f.extension().string())).string();
      std::string curve = "r_mm,sr_MPa,st_MPa,sz_MPa\n";
      constexpr int points = 400;
      std::vector<double> radii{cyl->plastic_radius()};  // exactly on R_c, where σ_θ peaks
      for (int q = 0; q <= points; ++q)
        radii.push_back(std::lerp(risnes->inner_radius, risnes->outer_radius, static_cast<double>(q) / points));
      std::sort(radii.begin(), radii.end());
      for (const double r : radii) {
        const AxisymmetricStress st = cyl->stress(r);
        fmt::format_to(std::back_inserter(curve), "{:.4f},{:.6f},{:.6f},{:.6f}\n", r * 1e3, st.r / 1e6,
                       st.theta / 1e6, st.z / 1e6);
      }
      write_file_atomically(ctx.out_dir / curve_file, curve);
    }
    nlohmann::json result{{"file", file},
                          {"regions", "rings"},
                          {"rings", ring_edges.size() - 1},
                          {"peak_st_Pa", peak_st},
                          {"peak_st_radius_m", peak_r}};
    if (cyl) {
      result["risnes"] = {{"profile_file", curve_file},
                          {"plastic_radius_m", cyl->plastic_radius()},
                          {"peak_st_radius_minus_plastic_radius_m", peak_r - cyl->plastic_radius()},
                          {"max_relative_difference_beyond_2Ri", worst_far},
                          {"peak_st_ring_m", {peak_r0, peak_r1}},
                          {"cohesion_Pa", risnes->cohesion},
                          {"friction_angle_deg", risnes->friction_angle},
                          {"poisson_ratio", risnes->poisson_ratio}};
      if (measured) result["risnes"]["properties_from"] = measured_json();
    }
    return result;
  }

  nlohmann::json run_cartesian(StageContext& ctx) const {
    const Simulation& sim = ctx.sim;
    const bool spheres = set == RegionSet::spheres;
    std::string out = spheres ? "x_m,y_m,z_m,radius_m" : "x_lo_m,y_lo_m,x_hi_m,y_hi_m";
    out += ",sxx_MPa,syy_MPa,szz_MPa,sxy_MPa,sxz_MPa,syz_MPa,particles,porosity,coordination_number\n";
    double mean_porosity = 0.0;
    for (const Region& r : regions) {
      const RegionMeasurement m = measure_region(sim, r);
      if (const auto* s = std::get_if<SphereRegion>(&r))
        fmt::format_to(std::back_inserter(out), "{:.6e},{:.6e},{:.6e},{:.6e}", s->centre.x, s->centre.y, s->centre.z,
                       s->radius);
      else if (const auto* d = std::get_if<DiscColumn>(&r))
        fmt::format_to(std::back_inserter(out), "{:.6e},{:.6e},{:.6e},{:.6e}", d->x - d->radius, d->y - d->radius,
                       d->x + d->radius, d->y + d->radius);
      else if (const auto* q = std::get_if<RectangleColumn>(&r))
        fmt::format_to(std::back_inserter(out), "{:.6e},{:.6e},{:.6e},{:.6e}", q->x_lo, q->y_lo, q->x_hi, q->y_hi);
      const StressTensor& t = m.stress;
      fmt::format_to(std::back_inserter(out), ",{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{},{:.6f},{:.4f}\n",
                     t.xx / 1e6, t.yy / 1e6, t.zz / 1e6, t.xy / 1e6, t.xz / 1e6, t.yz / 1e6, m.particles, m.porosity,
                     m.coordination_number);
      mean_porosity += m.porosity / static_cast<double>(regions.size());
    }
    write_file_atomically(ctx.out_dir / file, out);
    return {{"file", file},
            {"regions", spheres ? "spheres" : "columns"},
            {"count", regions.size()},
            {"mean_porosity", mean_porosity}};
  }
};

/// The annuli of `sectors` and `rings`.
constexpr std::array<Parameter<MeasureStage>, 5> measure_parameters{{
    {required(quantity_parameter("inner_radius", Dimension::length, "mm", Range::non_negative(),
                                 Range::closed(0.0, 1.0), "`sectors`, `rings` without `radii`: the inner radius …")),
     &MeasureStage::inner_radius},
    {required(quantity_parameter("outer_radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0),
                                 "… and the outer one, above it")),
     &MeasureStage::outer_radius},
    {count_parameter("sectors", Range::closed(2.0, 3600.0), Range::closed(4.0, 720.0),
                     "`sectors`: their number around the axis (even with `fold`)"),
     &MeasureStage::sectors},
    {default_from(quantity_parameter("sector_width", Dimension::angle, "deg", Range::closed(0.0, 360.0),
                                     Range::closed(0.0, 180.0), "`sectors`: each one's angular width"),
                  "0 = 360°/`sectors`"),
     &MeasureStage::sector_width_deg},
    {count_parameter("rings", Range::closed(1.0, 10000.0), Range::closed(1.0, 1000.0),
                     "`rings` without `radii`: equal rings between `inner_radius` and `outer_radius`"),
     &MeasureStage::rings},
}};

/// The lists and the analytic tables' values (their defaults, the study's Castlegate, below).
constexpr double default_poisson_ratio = 0.2;
constexpr double default_cohesion = 4.3e6;
constexpr double default_friction_angle = 46.5;
constexpr std::array<ParameterInfo, 6> measure_region_parameters{{
    required(list_parameter("radii", Dimension::length, "mm", Range::non_negative(), Range::closed(0.0, 1.0),
                            "`rings`: the ring edges, increasing (instead of `inner_radius`, `outer_radius`, `rings`)")),
    required(quantity_parameter("radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-5, 1.0),
                                "`spheres`, `columns` with `centres`: the regions' radius")),
    required(list_parameter("cells", Dimension::dimensionless, "", Range::closed(1.0, 10000.0),
                            Range::closed(1.0, 1000.0), "`columns`: [n_x, n_y] rectangles")),
    required(list_parameter("lo", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                            "`columns`: [x, y] of the lower corner (or `span = \"walls\"`) …")),
    required(list_parameter("hi", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                            "… and of the upper one")),
    required(list_parameter("centres", Dimension::length, "mm", {}, Range::closed(-10.0, 10.0),
                            "`spheres`: [[x, y, z], …]; `columns`: [[x, y], …] (instead of `grid`)")),
}};
constexpr std::array<ParameterInfo, 4> kirsch_parameters{{
    required(quantity_parameter("sigma_H", Dimension::stress, "MPa", {}, Range::closed(0.0, 1e9),
                                "σH along x, compression positive")),
    required(quantity_parameter("sigma_h", Dimension::stress, "MPa", {}, Range::closed(0.0, 1e9), "σh along y")),
    required(quantity_parameter("sigma_v", Dimension::stress, "MPa", {}, Range::closed(0.0, 1e9),
                                "σv along the hole axis z")),
    required(quantity_parameter("hole_radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0),
                                "a")),
}};
constexpr ParameterInfo analytic_poisson_parameter =
    number_parameter("poisson_ratio", {-1.0, 0.5, true, true}, Range::closed(0.0, 0.49),
                     "ν of σzz (Kirsch, plane strain) or σ_z = ν(σ_r + σ_θ) (Risnes); or `properties_from`");
constexpr std::array<ParameterInfo, 3> risnes_parameters{{
    required(quantity_parameter("inner_radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 1.0),
                                "R_i: the hole")),
    required(quantity_parameter("outer_radius", Dimension::length, "mm", Range::positive(), Range::closed(1e-4, 10.0),
                                "R_o, above R_i")),
    required(quantity_parameter("outer_stress", Dimension::stress, "MPa", Range::non_negative(),
                                Range::closed(0.0, 1e9), "σ_o at R_o, at most the collapse load")),
}};
constexpr ParameterInfo risnes_cohesion_parameter =
    quantity_parameter("cohesion", Dimension::stress, "MPa", Range::positive(), Range::closed(1e4, 1e9),
                       "C of the Mohr–Coulomb zone; or `properties_from`");
constexpr ParameterInfo risnes_friction_angle_parameter =
    quantity_parameter("friction_angle", Dimension::angle, "deg", {0.0, 90.0, true, true}, Range::closed(5.0, 70.0),
                       "φ of the Mohr–Coulomb zone; or `properties_from`");
constexpr ParameterInfo fit_sigma3_max_parameter = default_from(
    quantity_parameter("fit_sigma3_max", Dimension::stress, "MPa", Range::non_negative(), Range::closed(0.0, 1e9),
                       "with `properties_from`: refit C, φ to the peaks with σ3 up to this"),
    "the summary's fit");

/// `properties_from` of a kirsch/risnes table: the macro-properties of a triaxial run or a
/// calibration instead of the values written in the table (which it then refuses).
std::optional<MeasuredMaterial> read_properties_from(Config& k, std::initializer_list<const char*> replaced,
                                                     bool mohr_coulomb) {
  if (!k.has("properties_from")) {
    for (const char* key : {"poisson_source", "fit_sigma3_max"})
      if (k.has(key)) k.fail(key, "applies only with properties_from");
    return std::nullopt;
  }
  for (const char* key : replaced)
    if (k.has(key)) k.fail(key, "give either this value or properties_from, not both");
  const std::string path = k.string("properties_from", std::nullopt);
  const std::string name = k.choice("poisson_source", "walls", {"walls", "bulk", "walls_10", "bulk_10"});
  const PoissonSource source = name == "walls"      ? PoissonSource::walls
                               : name == "bulk"     ? PoissonSource::bulk
                               : name == "walls_10" ? PoissonSource::walls_10
                                                    : PoissonSource::bulk_10;
  std::optional<double> fit_sigma3_max;
  if (k.has("fit_sigma3_max")) {
    if (!mohr_coulomb)
      k.fail("fit_sigma3_max", "applies to a risnes table only: Kirsch takes ν alone, not the Mohr–Coulomb fit");
    fit_sigma3_max = read_parameter(k, fit_sigma3_max_parameter, std::nullopt);
  }
  try {
    return read_measured_material(path, source, fit_sigma3_max);
  } catch (const InputError& e) {
    k.fail("properties_from", e.what());
  }
}

double checked_poisson(const Config& k, const MeasuredMaterial& m) {
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    k.fail("properties_from", fmt::format("'{}': the confined tests' mean Poisson ratio {:.6g} is outside (-1, 0.5)",
                                          m.summary, m.poisson_ratio));
  return m.poisson_ratio;
}

}  // namespace

std::unique_ptr<Stage> make_measure_stage(Config& cfg, const StageSetting&) {
  auto s = std::make_unique<MeasureStage>();
  const std::string set = cfg.choice("regions", "sectors", {"sectors", "rings", "spheres", "columns"});
  s->set = set == "sectors" ? RegionSet::sectors
           : set == "rings" ? RegionSet::rings
           : set == "spheres" ? RegionSet::spheres
                              : RegionSet::columns;
  s->file = cfg.output_name("file", set + ".csv");
  s->axis = read_vertical_axis(cfg);
  ParameterReader read(cfg, measure_parameters, *s);
  if (s->set == RegionSet::sectors || (s->set == RegionSet::rings && !cfg.has("radii"))) {
    read("inner_radius");
    read("outer_radius");
    if (!(s->outer_radius > s->inner_radius))
      cfg.fail("outer_radius", fmt::format("{} m must exceed inner_radius = {} m", s->outer_radius, s->inner_radius));
  }
  if (s->set == RegionSet::sectors) {
    read("sectors");
    read("sector_width");
    s->fold = cfg.boolean("fold", true);
    if (s->fold && s->sectors % 2 != 0) cfg.fail("sectors", "must be even when fold = true");
  } else if (s->set == RegionSet::rings) {
    if (cfg.has("radii")) {
      s->ring_edges = read_list_parameter(cfg, measure_region_parameters[0]);
      if (s->ring_edges.size() < 2) cfg.fail("radii", "needs at least two radii (the edges of one ring)");
      for (std::size_t k = 1; k < s->ring_edges.size(); ++k)
        if (!(s->ring_edges[k] > s->ring_edges[k - 1]))
          cfg.fail("radii", fmt::format("must increase: element {} = {} m follows {} m", k, s->ring_edges[k],
                                        s->ring_edges[k - 1]));
    } else {
      const auto n = static_cast<std::size_t>(read("rings"));
      for (std::size_t k = 0; k <= n; ++k)
        s->ring_edges.push_back(s->inner_radius +
                                (s->outer_radius - s->inner_radius) * static_cast<double>(k) / static_cast<double>(n));
    }
    s->inner_radius = s->ring_edges.front();
    s->outer_radius = s->ring_edges.back();
  } else {
    const bool spheres = s->set == RegionSet::spheres;
    if (!spheres && cfg.is_table("grid")) {
      // Rectangle columns tiling [lo, hi] in x–y, `cells` = [n_x, n_y] (porosity maps, §9).
      // span = "walls" tiles the current box between the planar x and y walls instead.
      Config g = cfg.table("grid");
      const std::vector<double> cells = read_list_parameter(g, measure_region_parameters[2]);
      if (cells.size() != 2 || cells[0] != std::floor(cells[0]) || cells[1] != std::floor(cells[1]))
        g.fail("cells", "expected two whole numbers [n_x, n_y]");
      s->grid_cells = {static_cast<int>(cells[0]), static_cast<int>(cells[1])};
      if (g.choice("span", "corners", {"corners", "walls"}) == "walls") {
        s->grid_spans_walls = true;
      } else {
        const std::vector<double> lo = read_list_parameter(g, measure_region_parameters[3]);
        const std::vector<double> hi = read_list_parameter(g, measure_region_parameters[4]);
        if (lo.size() != 2) g.fail("lo", "expected [x, y]");
        if (hi.size() != 2) g.fail("hi", "expected [x, y]");
        if (!(hi[0] > lo[0] && hi[1] > lo[1])) g.fail("hi", "must exceed lo in x and y");
        s->regions = rectangle_grid(lo[0], lo[1], hi[0], hi[1], s->grid_cells);
      }
      g.finish();
    } else {
      const double radius = read_parameter(cfg, measure_region_parameters[1], std::nullopt);
      for (const Vec3& p : read_points_parameter(cfg, measure_region_parameters[5], spheres ? 3 : 2)) {
        if (spheres) s->regions.emplace_back(SphereRegion{p, radius});
        else s->regions.emplace_back(DiscColumn{p.x, p.y, radius});
      }
    }
  }
  auto analytic_in_hole = [&](const char* key, double hole) {
    if (s->inner_radius < hole)
      cfg.fail(s->set == RegionSet::rings && cfg.has("radii") ? "radii" : "inner_radius",
               fmt::format("{} m is inside the hole: {}'s field is defined for r ≥ {} m", s->inner_radius, key, hole));
  };
  if (cfg.is_table("kirsch")) {
    if (s->set == RegionSet::spheres || s->set == RegionSet::columns)
      cfg.fail("kirsch", "the analytic comparison needs regions = \"sectors\" or \"rings\"");
    Config k = cfg.table("kirsch");
    KirschProblem p{};
    p.sigma_H = read_parameter(k, kirsch_parameters[0], std::nullopt);
    p.sigma_h = read_parameter(k, kirsch_parameters[1], std::nullopt);
    p.sigma_v = read_parameter(k, kirsch_parameters[2], std::nullopt);
    const std::optional<MeasuredMaterial> measured = read_properties_from(k, {"poisson_ratio"}, false);
    p.poisson_ratio = measured ? checked_poisson(k, *measured)
                               : read_parameter(k, analytic_poisson_parameter, default_poisson_ratio);
    p.hole_radius = read_parameter(k, kirsch_parameters[3], std::nullopt);
    k.finish();
    analytic_in_hole("kirsch", p.hole_radius);
    s->kirsch = p;
    s->measured = measured;
  }
  if (cfg.is_table("risnes")) {
    if (s->set != RegionSet::rings) cfg.fail("risnes", "the Risnes profile needs regions = \"rings\"");
    if (s->kirsch) cfg.fail("risnes", "give either kirsch or risnes, not both");
    Config k = cfg.table("risnes");
    RisnesProblem p{};
    p.inner_radius = read_parameter(k, risnes_parameters[0], std::nullopt);
    p.outer_radius = read_parameter(k, risnes_parameters[1], std::nullopt);
    const std::optional<MeasuredMaterial> measured =
        read_properties_from(k, {"cohesion", "friction_angle", "poisson_ratio"}, true);
    if (measured) {
      if (!measured->has_mohr_coulomb)
        k.fail("properties_from", fmt::format("'{}' has no Mohr-Coulomb fit (it needs peaks at two or more "
                                              "confining stresses)", measured->summary));
      if (!(measured->cohesion_Pa > 0.0 && measured->friction_angle_deg > 0.0 && measured->friction_angle_deg < 90.0))
        k.fail("properties_from", fmt::format("'{}': C = {:.6g} MPa, φ = {:.6g}° is not a Mohr-Coulomb material "
                                              "(C > 0, 0 < φ < 90°)",
                                              measured->summary, measured->cohesion_Pa / 1e6,
                                              measured->friction_angle_deg));
      p.cohesion = measured->cohesion_Pa;
      p.friction_angle = measured->friction_angle_deg;
      p.poisson_ratio = checked_poisson(k, *measured);
    } else {
      p.cohesion = read_parameter(k, risnes_cohesion_parameter, default_cohesion);
      p.friction_angle = read_parameter(k, risnes_friction_angle_parameter, default_friction_angle);
      p.poisson_ratio = read_parameter(k, analytic_poisson_parameter, default_poisson_ratio);
    }
    p.outer_stress = read_parameter(k, risnes_parameters[2], std::nullopt);
    if (!(p.outer_radius > p.inner_radius))
      k.fail("outer_radius", fmt::format("{} m must exceed inner_radius = {} m", p.outer_radius, p.inner_radius));
    const double collapse = risnes_collapse_stress(p);
    if (p.outer_stress > collapse)
      k.fail("outer_stress", fmt::format("{:.6g} MPa exceeds the collapse load {:.6g} MPa of this cylinder (the "
                                         "whole wall would be plastic; docs/model.md §8b)",
                                         p.outer_stress / 1e6, collapse / 1e6));
    k.finish();
    analytic_in_hole("risnes", p.inner_radius);
    if (s->outer_radius > p.outer_radius * (1.0 + 1e-9))
      cfg.fail("outer_radius", fmt::format("{} m lies beyond risnes.outer_radius = {} m", s->outer_radius,
                                           p.outer_radius));
    s->risnes = p;
    s->measured = measured;
  }
  return s;
}

void describe_measure_parameters(std::vector<DescribedParameter>& rows) {
  describe_parameters(rows, "`measure`", measure_parameters);
  for (const std::size_t k : {std::size_t{0}, std::size_t{1}, std::size_t{5}})
    rows.push_back({"`measure`", measure_region_parameters[k], 0.0, std::nullopt});
  for (const std::size_t k : {std::size_t{2}, std::size_t{3}, std::size_t{4}})
    rows.push_back({"`measure` `grid`", measure_region_parameters[k], 0.0, std::nullopt});
  describe_parameters(rows, "`measure` `kirsch`", kirsch_parameters);
  rows.push_back({"`measure` `kirsch`, `risnes`", analytic_poisson_parameter, default_poisson_ratio, std::nullopt});
  describe_parameters(rows, "`measure` `risnes`", risnes_parameters);
  rows.push_back({"`measure` `risnes`", risnes_cohesion_parameter, default_cohesion, std::nullopt});
  rows.push_back({"`measure` `risnes`", risnes_friction_angle_parameter, default_friction_angle, std::nullopt});
  rows.push_back({"`measure` `kirsch`, `risnes`", fit_sigma3_max_parameter, 0.0, std::nullopt});
}

}  // namespace dembreak
