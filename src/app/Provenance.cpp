#include "app/Provenance.h"

#include <openssl/evp.h>

#include <array>
#include <fmt/format.h>

#include "core/Error.h"

namespace dembreak {

std::string sha256_hex(std::string_view bytes) {
  std::array<unsigned char, EVP_MAX_MD_SIZE> digest{};
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest.data(), &length, EVP_sha256(), nullptr) != 1)
    throw SimulationError("SHA-256 of the resolved scenario failed (OpenSSL EVP_Digest)");
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) hex += fmt::format("{:02x}", digest[i]);
  return hex;
}

namespace {

// The scenario's own words for each choice ([material] and [crushing] keys, docs/user-guide.md).
const char* name(StiffnessConvention c) {
  switch (c) {
    case StiffnessConvention::pfc4: return "pfc4";
    case StiffnessConvention::pfc5: return "pfc5";
    case StiffnessConvention::constant: return "constant";
  }
  return "?";
}
const char* name(ContactModel m) { return m == ContactModel::hertz_mindlin ? "hertz_mindlin" : "linear"; }
const char* name(CrushStrengthDistribution d) {
  switch (d) {
    case CrushStrengthDistribution::weibull: return "weibull";
    case CrushStrengthDistribution::constant: return "constant";
    case CrushStrengthDistribution::normal: return "normal";
  }
  return "?";
}
const char* name(CrushForce f) { return f == CrushForce::total ? "total" : "linear_only"; }
const char* name(CrushRecovery r) {
  switch (r) {
    case CrushRecovery::relative: return "relative";
    case CrushRecovery::absolute: return "absolute";
    case CrushRecovery::none: return "none";
  }
  return "?";
}

}  // namespace

nlohmann::json provenance(std::string_view resolved_scenario, const Simulation& sim,
                          const nlohmann::json& stage_reports) {
  const CrushingSettings& c = sim.crushing.settings;
  nlohmann::json interpretation{
      {"contact_law", name(sim.contact_law.model)},
      {"crushing",
       {{"enabled_at_end", c.enabled},
        {"strength_distribution", name(c.distribution)},
        {"mean_strength_Pa", c.mean_strength},
        {"crush_force", name(c.force)},
        {"crushed_stiffness_factor", c.crushed_stiffness_factor},
        {"crushed_radius_factor", c.crushed_radius_factor},
        {"recovery", name(c.recovery)},
        {"crush_scales_bonds", c.scales_bonds},
        {"crush_breaks_bonds", c.breaks_bonds}}}};
  if (sim.contact_law.model == ContactModel::linear)
    interpretation["stiffness_convention"] = name(sim.contact_law.linear.convention);
  nlohmann::json bands = nlohmann::json::array();
  for (const auto& report : stage_reports)
    if (report.contains("breakout"))
      bands.push_back({{"stage", report.value("name", "")},
                       {"band_rule", report["breakout"].value("band_rule", "")},
                       {"hole_cells", report["breakout"]["analysis"].value("hole_cells", "")}});
  if (!bands.empty()) interpretation["breakout"] = bands;
  return {{"scenario_sha256", sha256_hex(resolved_scenario)}, {"interpretation", interpretation}};
}

}  // namespace dembreak
