#pragma once
// summary.json's `provenance`: what a result was computed from, beyond the build (`build`): the
// resolved scenario's SHA-256 (the same as `sha256sum scenario.resolved.toml`) and the readings of
// the model the code chose where the literature leaves a choice (docs/model.md: the stiffness
// convention §1.2, the crushing force, strength and recovery §6, the band rule §9).
#include <nlohmann/json.hpp>
#include <string_view>

#include "engine/Simulation.h"

namespace dembreak {

/// Lower-case hex SHA-256 of `bytes` (OpenSSL's libcrypto).
std::string sha256_hex(std::string_view bytes);

/// The provenance block: `resolved_scenario` is the text written as scenario.resolved.toml,
/// `stage_reports` the stages' summary.json reports (the breakout stages' band rules).
nlohmann::json provenance(std::string_view resolved_scenario, const Simulation& sim,
                          const nlohmann::json& stage_reports);

}  // namespace dembreak
