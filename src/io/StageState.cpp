#include "io/StageState.h"

#include <fmt/format.h>

#include "core/Error.h"

namespace dembreak {

StageState StageState::from_legacy(const std::array<std::uint64_t, 3>& stage_aux,
                                   const std::vector<double>& stage_values, std::string checkpoint) {
  if (stage_aux == std::array<std::uint64_t, 3>{} && stage_values.empty()) return {};
  BinaryWriter out;
  out.put(legacy_layout);
  out.put(stage_aux);
  out.put_vector(stage_values);
  return {std::move(out.buffer), std::move(checkpoint)};
}

void StageState::refuse(std::string_view record, std::string_view why) const {
  throw InputError(fmt::format("checkpoint '{}': the running stage's progress ({} bytes) is not a {} record ({})",
                               checkpoint_, bytes_.size(), record, why));
}

}  // namespace dembreak
