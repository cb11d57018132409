#include "stage/Progress.h"

#include <fmt/format.h>

#include <cstdio>

namespace dembreak {

void Progress::begin_stage(const std::string& label, std::uint64_t planned_steps) {
  label_ = label;
  planned_ = planned_steps;
  start_ = last_ = std::chrono::steady_clock::now();
}

void Progress::update(std::uint64_t step_in_stage, double sim_time, double unbalanced_ratio) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string eta = "?";
  if (planned_ > 0 && step_in_stage > 0) {
    const double remaining = elapsed * (static_cast<double>(planned_) / static_cast<double>(step_in_stage) - 1.0);
    eta = fmt::format("{:.0f} s", remaining > 0 ? remaining : 0.0);
  }
  std::fprintf(stderr, "\r\033[K%s",
               fmt::format("[{}] step {}{} t={:.4g} s R_unb={:.3g} ETA {}", label_, step_in_stage,
                           planned_ ? fmt::format("/{}", planned_) : "", sim_time, unbalanced_ratio, eta)
                   .c_str());
  std::fflush(stderr);
}

void Progress::end_stage() {
  if (!enabled_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
}

}  // namespace dembreak
