#pragma once
// history.csv: step, time, stage, kinetic_energy, unbalanced_ratio, contacts, dt, then one
// stress column per wall (compression positive, Pa).
#include <filesystem>
#include <memory>
#include <string>

#include "engine/Simulation.h"
#include "io/AtomicFile.h"

namespace dembreak {

class HistoryWriter {
 public:
  HistoryWriter() = default;
  HistoryWriter(const std::filesystem::path& path, const Simulation& sim);
  /// `unbalanced_ratio` is passed in: the caller has just computed it.
  void record(const Simulation& sim, const std::string& stage, double unbalanced_ratio);
  void commit();

 private:
  std::unique_ptr<AtomicStream> out_;
};

}  // namespace dembreak
