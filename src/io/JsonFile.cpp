#include "io/JsonFile.h"

#include <fmt/format.h>

#include <fstream>

#include "core/Error.h"

namespace dembreak {

nlohmann::json read_json_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(fmt::format("'{}': cannot be opened", file.string()));
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded()) throw InputError(fmt::format("'{}': not valid JSON", file.string()));
  return j;
}

}  // namespace dembreak
