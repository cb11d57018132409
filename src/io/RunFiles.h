#pragma once
// The files a run writes into its --out folder under fixed names: read by the command line (what
// --overwrite removes), the scenario parser (output names a scenario may not take), the writers of
// the logs and checkpoints, and the sweep (which checkpoint a stopped run resumes from).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace dembreak::run_files {

/// The run's own outputs, whose presence marks a folder as holding an earlier run.
inline constexpr std::array<std::string_view, 5> outputs = {"summary.json", "history.csv", "history.csv.part",
                                                            "timing.json", "scenario.resolved.toml"};
/// The logs every run writes beside them: the bond breaks, the crushing events, the grain-size curve.
inline constexpr std::string_view crack_log = "cracks.csv";
inline constexpr std::string_view crushing_log = "crushing.csv";
inline constexpr std::string_view size_curve = "psd.csv";
inline constexpr std::string_view periodic_checkpoint = "checkpoint.ckpt";    ///< output.checkpoint_interval
inline constexpr std::string_view interrupted_checkpoint = "interrupted.ckpt";  ///< SIGINT or SIGTERM
inline constexpr std::string_view failed_checkpoint = "failed.ckpt";          ///< a simulation failure

/// checkpoint-<step>-<stage>.ckpt: the periodic checkpoints kept with output.keep_checkpoints.
inline std::string numbered_checkpoint(std::uint64_t step, std::string_view stage) {
  return fmt::format("checkpoint-{:010d}-{}.ckpt", step, stage);
}

/// Whether `name` is one of the checkpoints above or a numbered one.
inline bool is_checkpoint(std::string_view name) {
  if (name == periodic_checkpoint || name == interrupted_checkpoint || name == failed_checkpoint) return true;
  constexpr std::string_view prefix = "checkpoint-", suffix = ".ckpt";
  constexpr std::size_t digits = 10;
  if (name.size() <= prefix.size() + digits + 1 + suffix.size() || !name.starts_with(prefix) ||
      !name.ends_with(suffix) || name[prefix.size() + digits] != '-')
    return false;
  const std::string_view step = name.substr(prefix.size(), digits);
  return std::all_of(step.begin(), step.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace dembreak::run_files
