#pragma once
// history.csv: step, time_s, stage, kinetic_energy_J, unbalanced_ratio, contacts, dt_s, then one
// stress_<wall>_Pa column per wall (compression positive), then the damage so far: grains crushed and
// bonds broken over the whole run. Rows are kept in memory; while the run is
// going (checkpoints, failures) they are written to history.csv.part, and history.csv appears
// only when the run has finished.
#include <filesystem>
#include <string>

#include "engine/Simulation.h"

namespace dembreak {

class HistoryWriter {
 public:
  HistoryWriter() = default;
  HistoryWriter(std::filesystem::path path, const Simulation& sim);
  /// `unbalanced_ratio` is passed in: the caller has just computed it.
  void record(const Simulation& sim, const std::string& stage, double unbalanced_ratio);
  /// Writes the rows so far to "<path>.part" (atomically).
  void flush_partial() const;
  /// Writes the finished file and removes the ".part" one.
  void commit() const;
  const std::string& text() const { return text_; }
  /// Continues from the rows of an earlier run (resume from a checkpoint), under this writer's
  /// header (a checkpoint written before the columns carried their units holds the old names).
  void restore(std::string text);

 private:
  std::filesystem::path path_;
  std::string text_;
};

}  // namespace dembreak
