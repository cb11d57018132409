#include "stage/MaterialProperties.h"

#include <fmt/format.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/Error.h"
#include "io/JsonFile.h"
#include "triaxial/TriaxialAnalysis.h"

namespace dembreak {

namespace {

/// The summary.json that `path` stands for (see the header).
std::filesystem::path summary_file(const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  if (!fs::exists(path)) throw InputError(fmt::format("'{}': no such file or folder", path.string()));
  fs::path calibration;
  if (fs::is_directory(path)) {
    if (fs::exists(path / "calibration.json")) calibration = path / "calibration.json";
    else if (fs::exists(path / "summary.json")) return path / "summary.json";
    else
      throw InputError(fmt::format("'{}': the folder has neither calibration.json (dembreak calibrate) nor "
                                   "summary.json (dembreak run)",
                                   path.string()));
  } else if (path.filename() == "calibration.json") {
    calibration = path;
  } else {
    return path;
  }
  const nlohmann::json c = read_json_file(calibration);
  if (!c.contains("best_summary") || !c["best_summary"].is_string())
    throw InputError(fmt::format("'{}': has no best_summary", calibration.string()));
  return calibration.parent_path() / c["best_summary"].get<std::string>();
}

}  // namespace

const char* poisson_key(PoissonSource source) {
  switch (source) {
    case PoissonSource::walls: return "poisson";
    case PoissonSource::bulk: return "poisson_bulk";
    case PoissonSource::walls_10: return "poisson_10";
    case PoissonSource::bulk_10: return "poisson_bulk_10";
  }
  return "poisson";
}

MeasuredMaterial read_measured_material(const std::string& path, PoissonSource source,
                                        std::optional<double> fit_sigma3_max) {
  MeasuredMaterial m;
  m.poisson_source = source;
  const std::filesystem::path file = summary_file(path);
  m.summary = file.string();
  const nlohmann::json j = read_json_file(file);
  if (!j.contains("triaxial") || !j["triaxial"].is_object())
    throw InputError(fmt::format("'{}': has no triaxial block (the run had no triaxial stage)", m.summary));
  const nlohmann::json& t = j["triaxial"];
  if (fit_sigma3_max) {
    std::vector<double> sigma3, sigma1;
    if (t.contains("peaks"))
      for (const auto& peak : t["peaks"])
        if (peak.contains("sigma3_Pa") && peak.contains("peak_sigma1_Pa") &&
            peak["sigma3_Pa"].get<double>() <= *fit_sigma3_max) {
          sigma3.push_back(peak["sigma3_Pa"].get<double>());
          sigma1.push_back(peak["peak_sigma1_Pa"].get<double>());
        }
    try {
      const MohrCoulombFit f = fit_mohr_coulomb(sigma3, sigma1);
      m.cohesion_Pa = f.cohesion;
      m.friction_angle_deg = f.friction_angle_deg;
      m.has_mohr_coulomb = true;
      m.fit_sigma3_Pa = sigma3;
    } catch (const std::invalid_argument& e) {
      throw InputError(fmt::format("'{}': no Mohr-Coulomb fit of the {} peaks with σ3 ≤ {:g} MPa: {}", m.summary,
                                   sigma3.size(), *fit_sigma3_max / 1e6, e.what()));
    }
  } else if (t.contains("cohesion_Pa") && t.contains("friction_angle_deg")) {
    m.has_mohr_coulomb = true;
    m.cohesion_Pa = t["cohesion_Pa"].get<double>();
    m.friction_angle_deg = t["friction_angle_deg"].get<double>();
  }
  const char* key = poisson_key(source);
  double sum = 0.0;
  if (t.contains("peaks"))
    for (const auto& peak : t["peaks"]) {
      if (!(peak.value("sigma3_Pa", 0.0) > 0.0) || !peak.contains(key) || !peak[key].is_number()) continue;
      sum += peak[key].get<double>();
      m.poisson_sigma3_Pa.push_back(peak["sigma3_Pa"].get<double>());
    }
  if (m.poisson_sigma3_Pa.empty())
    throw InputError(fmt::format("'{}': no confined test (σ3 > 0) with a '{}' value to take the Poisson ratio from",
                                 m.summary, key));
  m.poisson_ratio = sum / static_cast<double>(m.poisson_sigma3_Pa.size());
  return m;
}

}  // namespace dembreak
