#pragma once
// One-line progress display on a terminal: stage, step, simulated time, R_unb, ETA.
#include <chrono>
#include <cstdint>
#include <string>

namespace dembreak {

class Progress {
 public:
  explicit Progress(bool enabled) : enabled_(enabled) {}
  void begin_stage(const std::string& label, std::uint64_t planned_steps);
  void update(std::uint64_t step_in_stage, double sim_time, double unbalanced_ratio);
  void end_stage();
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  std::string label_;
  std::uint64_t planned_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace dembreak
