#pragma once
// Reading the JSON files other runs wrote (summary.json, calibration.json).
#include <filesystem>
#include <nlohmann/json.hpp>

namespace dembreak {

/// The parsed file; throws InputError naming the file when it cannot be opened or is not JSON.
nlohmann::json read_json_file(const std::filesystem::path& file);

}  // namespace dembreak
